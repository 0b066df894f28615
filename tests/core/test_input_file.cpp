// readInputFile / checkInputFile: only regular files within the size limit are read, and every
// refusal is one line naming the file.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include <psdr/core/error.h>
#include <psdr/core/input_file.h>

namespace psdr {
namespace {

namespace fs = std::filesystem;

class InputFile : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() / ("psdr_input_file_" + std::to_string(::getpid()));
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }
    fs::path dir_;
};

void expectRefused(const std::function<void()>& read, const fs::path& path, const std::string& problem) {
    try {
        read();
        ADD_FAILURE() << "no error for " << path;
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()), path.string() + ": " + problem);
    }
}

TEST_F(InputFile, ReadsRegularFilesWhole) {
    const fs::path file = dir_ / "a.txt";
    std::ofstream(file, std::ios::binary) << std::string("abc\0def", 7);
    EXPECT_EQ(readInputFile(file), std::string("abc\0def", 7));
    EXPECT_NO_THROW(checkInputFile(file));
    std::ofstream(dir_ / "empty.txt").close();
    EXPECT_EQ(readInputFile(dir_ / "empty.txt"), "");
}

TEST_F(InputFile, RefusesSpecialFilesWithoutBlocking) {
    const fs::path fifo = dir_ / "fifo", zero = dir_ / "zero.png";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    fs::create_symlink("/dev/zero", zero);
    for (const auto& [path, problem] : std::initializer_list<std::pair<fs::path, std::string>>{
             {fifo, "not a regular file (a FIFO)"},
             {zero, "not a regular file (a character device)"},
             {"/dev/zero", "not a regular file (a character device)"},
             {dir_, "not a regular file (a directory)"},
             {dir_ / "missing", "file not found"}}) {
        expectRefused([&] { readInputFile(path); }, path, problem);
        expectRefused([&] { checkInputFile(path); }, path, problem);
    }
}

TEST_F(InputFile, RefusesFilesBeyondTheLimit) {
    const fs::path file = dir_ / "big.bin";
    std::ofstream(file, std::ios::binary) << std::string(3 << 20, 'x');
    expectRefused([&] { readInputFile(file, 2 << 20); }, file, "file is larger than 2 MiB");
    expectRefused([&] { checkInputFile(file, 1000); }, file, "file is larger than 1000 bytes");
    EXPECT_EQ(readInputFile(file, 3 << 20).size(), size_t(3 << 20));
    // The default limit, on a sparse file (no disk space used).
    const fs::path sparse = dir_ / "sparse.bin";
    std::ofstream(sparse).close();
    fs::resize_file(sparse, kMaxInputBytes + 1);
    expectRefused([&] { readInputFile(sparse); }, sparse, "file is larger than 2 GiB");
    expectRefused([&] { checkInputFile(sparse); }, sparse, "file is larger than 2 GiB");
}

}  // namespace
}  // namespace psdr
