#include <psdr/apps/cli_parse.h>

#include <cctype>
#include <cfloat>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <psdr/core/camera.h>
#include <psdr/core/error.h>
#include <psdr/core/suggest.h>

namespace psdr::cli {
namespace {

// Shortest text that reads back as `value` (never 300 digits for a large bound).
std::string numberText(double value) {
    char text[32];
    std::snprintf(text, sizeof(text), "%.10g", value);
    return text;
}

std::string got(const std::string& input) { return " (got '" + input + "')"; }

// The long names (or the first name) of a command's options, for "did you mean".
std::vector<std::string> optionNames(const CLI::App& command) {
    std::vector<std::string> names;
    for (const CLI::Option* option : command.get_options()) {
        for (const std::string& name : option->get_lnames()) names.push_back("--" + name);
        for (const std::string& name : option->get_snames()) names.push_back("-" + name);
    }
    return names;
}

std::vector<std::string> commandNames(const CLI::App& app) {
    std::vector<std::string> names;
    for (const CLI::App* command : app.get_subcommands({})) names.push_back(command->get_name());
    return names;
}

// The command being parsed when the error came (the innermost one that was named), or the app.
CLI::App& activeCommand(CLI::App& app) {
    for (CLI::App* command : app.get_subcommands({}))
        if (command->parsed()) return activeCommand(*command);
    return app;
}

// The words after "…not expected: " in CLI11's ExtrasError.
std::vector<std::string> extraArguments(const std::string& message) {
    std::vector<std::string> words;
    const size_t colon = message.find(": ");
    std::istringstream in(colon == std::string::npos ? message : message.substr(colon + 2));
    for (std::string word; in >> word;) words.push_back(word);
    return words;
}

std::string extrasMessage(CLI::App& app, CLI::App& command, const std::string& message) {
    const std::vector<std::string> extras = extraArguments(message);
    // An unknown option first: its value, if any, is an extra too.
    std::string first = extras.empty() ? message : extras.front();
    for (const std::string& extra : extras)
        if (extra.size() > 1 && extra[0] == '-') {
            first = extra;
            break;
        }
    const bool top = &command == &app;
    const std::string where = top ? "" : command.get_name() + ": ";
    if (first.size() > 1 && first[0] == '-') {
        const std::string name = first.substr(0, first.find('='));
        return where + "unknown option '" + name + "'" + didYouMean(name, optionNames(command)) + " (see psdr-restir " +
               (top ? "" : command.get_name() + " ") + "--help)";
    }
    if (top)
        return "unknown command '" + first + "'" + didYouMean(first, commandNames(app)) +
               " (commands: " + nameList(commandNames(app)) + ")";
    return where + "unexpected argument '" + first + "' (see psdr-restir " + command.get_name() + " --help)";
}

}  // namespace

CLI::Validator wholeNumber(long long lo, long long hi) {
    const std::string range = hi == INT_MAX ? "at least " + std::to_string(lo)
                                            : "in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    return CLI::Validator(
        [lo, hi, range](std::string& input) {
            long long value = 0;
            const char* end = input.data() + input.size();
            const auto [stop, error] = std::from_chars(input.data(), end, value);
            if (error == std::errc::result_out_of_range) return "must be a whole number " + range + got(input);
            if (error != std::errc() || stop != end) return "expected a whole number" + got(input);
            if (value < lo || value > hi) return "must be " + range + got(input);
            return std::string();
        },
        hi == INT_MAX ? "INT >= " + std::to_string(lo)
                      : "INT in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

CLI::Validator finiteNumber(double lo, double hi, bool aboveLo) {
    const std::string range =
        aboveLo && lo == 0.0 && hi == HUGE_VAL ? "positive"
        : hi == HUGE_VAL                       ? (aboveLo ? "above " : "at least ") + numberText(lo)
                         : "in " + std::string(aboveLo ? "(" : "[") + numberText(lo) + ", " + numberText(hi) + "]";
    return CLI::Validator(
        [lo, hi, aboveLo, range](std::string& input) {
            char* end = nullptr;
            const double value = std::strtod(input.c_str(), &end);
            if (input.empty() || end != input.c_str() + input.size()) return "expected a number" + got(input);
            if (!(std::abs(value) <= double(FLT_MAX))) return "must be a finite number" + got(input);
            if (value < lo || value > hi || (aboveLo && value == lo)) return "must be " + range + got(input);
            return std::string();
        },
        "NUMBER " + range);
}

CLI::Validator oneOf(std::vector<std::string> names) {
    const std::string list = nameList(names);
    return CLI::Validator(
        [names, list](std::string& input) {
            for (const std::string& name : names)
                if (input == name) return std::string();
            return "unknown value '" + input + "'" + didYouMean(input, names) + " (" + list + ")";
        },
        "{" + list + "}");
}

CLI::Validator zeroOrOne() {
    return CLI::Validator(
        [](std::string& input) { return input == "0" || input == "1" ? std::string() : "must be 0 or 1" + got(input); },
        "{0, 1}");
}

CLI::Validator unsignedNumber() {
    return CLI::Validator(
        [](std::string& input) {
            uint64_t value = 0;
            const char* end = input.data() + input.size();
            const auto [stop, error] = std::from_chars(input.data(), end, value);
            if (!input.empty() && input[0] == '-') return "must not be negative" + got(input);
            if (error == std::errc::result_out_of_range) return "must be at most 18446744073709551615" + got(input);
            if (error != std::errc() || stop != end) return "expected a whole number" + got(input);
            return std::string();
        },
        "UINT64");
}

glm::ivec2 parseFilmSize(const std::string& text) {
    const size_t x = text.find_first_of("xX");
    glm::ivec2 size(0);
    const char* end = text.data() + text.size();
    const bool read = x != std::string::npos && x > 0 &&
                      std::from_chars(text.data(), text.data() + x, size.x).ptr == text.data() + x &&
                      std::from_chars(text.data() + x + 1, end, size.y).ptr == end && x + 1 < text.size();
    if (!read) fail("", "--resolution", "expected WIDTHxHEIGHT, e.g. 640x480" + got(text));
    if (size.x < 1 || size.y < 1 || size.x > kMaxFilmSide || size.y > kMaxFilmSide)
        fail("", "--resolution", "width and height must be in [1, " + std::to_string(kMaxFilmSide) + "]" + got(text));
    return size;
}

CLI::Validator filmSize() {
    return CLI::Validator(
        [](std::string& input) {
            try {
                parseFilmSize(input);
            } catch (const Error& e) {
                const std::string message = e.what();
                return message.substr(message.find(": ") + 2);  // without "--resolution: ", which CLI11 adds
            }
            return std::string();
        },
        "WIDTHxHEIGHT");
}

CLI::Validator definition() {
    return CLI::Validator(
        [](std::string& input) {
            const size_t equals = input.find('=');
            if (equals == std::string::npos || equals == 0) return "expected NAME=VALUE" + got(input);
            for (size_t i = 0; i < equals; ++i)
                if (!std::isalnum(static_cast<unsigned char>(input[i])) && input[i] != '_')
                    return "a parameter name has only letters, digits and '_'" + got(input);
            return std::string();
        },
        "NAME=VALUE");
}

int reportParseError(CLI::App& app, const CLI::ParseError& error) {
    if (error.get_exit_code() == 0) return app.exit(error);  // --help, --version
    CLI::App& command = activeCommand(app);
    const std::string where = &command == &app ? "" : command.get_name() + ": ";
    std::string message = error.what();
    if (dynamic_cast<const CLI::ExtrasError*>(&error)) {
        message = extrasMessage(app, command, message);
    } else if (dynamic_cast<const CLI::RequiredError*>(&error) && &command == &app) {
        // No command was recognised: the first word left over is the misspelt one, if any.
        const std::vector<std::string> rest = app.remaining();
        message = rest.empty() ? "a command is needed: " + nameList(commandNames(app)) + " (see psdr-restir --help)"
                               : extrasMessage(app, app, "unexpected: " + rest.front());
    } else if (dynamic_cast<const CLI::RequiredError*>(&error)) {
        message = where + message + " (see psdr-restir " + command.get_name() + " --help)";
    } else if (dynamic_cast<const CLI::ConversionError*>(&error) && message.rfind("Could not convert: ", 0) == 0) {
        // "Could not convert: --seed = abc"
        const std::string what = message.substr(19);
        const size_t equals = what.find(" = ");
        message = where + (equals == std::string::npos
                               ? what
                               : what.substr(0, equals) + ": cannot read '" + what.substr(equals + 3) + "'");
    } else if (dynamic_cast<const CLI::ArgumentMismatch*>(&error)) {
        // "--spp: 1 required INT:INT in [1, 1048576] missing"
        message = where + message.substr(0, message.find(':')) + ": needs a value";
    } else {
        message = where + message;
    }
    for (char& c : message)
        if (c == '\n') c = ' ';
    std::fprintf(stderr, "psdr-restir: error: %s\n", message.c_str());
    return 1;
}

}  // namespace psdr::cli
