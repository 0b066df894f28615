#!/usr/bin/env python3
"""The layering of docs/architecture.md, checked on the sources.

- Library code (ad, core, geometry, reservoir, integrators, apps) includes project headers only as
  <psdr/LAYER/...>, never quoted, and never tests/, bench/ or fuzz/.
- A file includes only its own layer or the layers below it:
  ad < core < core/io < geometry < reservoir < integrators < apps.
- Inside integrators/ and apps/, the include graph between sub-folders has no cycle.
- The Python binding (python/) is a consumer of the public facade, as a user's program is: of the
  project's headers it includes only <psdr/psdr.h> and <psdr/apps/facade/...>.

Usage: layering.py SOURCE_DIR. Prints one line per violation; exit status 1 when there is one.
"""
import os
import re
import sys

LAYERS = ['ad', 'core', 'core/io', 'geometry', 'reservoir', 'integrators', 'apps']
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]', re.M)


def layer_of(path):
    """The layer a project path (relative to the source root) belongs to, or None."""
    best = None
    for layer in LAYERS:
        if path == layer or path.startswith(layer + '/'):
            if best is None or len(layer) > len(best):
                best = layer
    return best


def folder_of(path):
    return os.path.dirname(path)


def find_cycle(graph):
    """One cycle of the directed graph {node: set(nodes)} as a list, or None."""
    state = {}

    def visit(node, stack):
        state[node] = 'open'
        stack.append(node)
        for succ in sorted(graph.get(node, ())):
            if state.get(succ) == 'open':
                return stack[stack.index(succ):] + [succ]
            if succ not in state:
                cycle = visit(succ, stack)
                if cycle:
                    return cycle
        state[node] = 'done'
        stack.pop()
        return None

    for node in sorted(graph):
        if node not in state:
            cycle = visit(node, [])
            if cycle:
                return cycle
    return None


def includes(root, top):
    """(source, quote, target, 'source:line') of every #include in the C++ files under `top`."""
    for dirpath, _, names in os.walk(os.path.join(root, top)):
        for name in sorted(names):
            if not name.endswith(('.h', '.cpp')):
                continue
            full = os.path.join(dirpath, name)
            source = os.path.relpath(full, root)
            with open(full, encoding='utf-8') as f:
                text = f.read()
            for match in INCLUDE.finditer(text):
                quote, target = match.groups()
                yield source, quote, target, f'{source}:{text.count(chr(10), 0, match.start()) + 1}'


def facade_consumer_problems(root, top):
    """Includes of project headers other than the facade's in the sources under `top`."""
    problems = []
    for _, quote, target, where in includes(root, top):
        if quote == '"':
            problems.append(f'{where}: the binding includes "{target}"; it uses only <psdr/psdr.h>')
        elif target.startswith('psdr/') and target != 'psdr/psdr.h' and not target.startswith('psdr/apps/facade/'):
            problems.append(f'{where}: the binding includes <{target}>; it uses only <psdr/psdr.h>')
    return problems


def main(root):
    problems = []
    folder_graph = {}
    for top in ['ad', 'core', 'geometry', 'reservoir', 'integrators', 'apps']:
        for source, quote, target, where in includes(root, top):
            own = layer_of(source)
            if quote == '"':
                problems.append(f'{where}: project headers are included as <psdr/...>, not "{target}"')
                continue
            if not target.startswith('psdr/'):
                continue  # a system or third-party header
            path = target[len('psdr/'):]
            if path.startswith(('tests/', 'bench/', 'fuzz/')):
                problems.append(f'{where}: library code includes {path}')
                continue
            theirs = layer_of(path)
            if theirs is None:
                problems.append(f'{where}: <{target}> is not in a layer')
            elif LAYERS.index(theirs) > LAYERS.index(own):
                problems.append(f'{where}: {own} includes the higher layer {theirs} (<{target}>)')
            elif own in ('integrators', 'apps') and theirs == own:
                a, b = folder_of(source), folder_of(path)
                if a != b:
                    folder_graph.setdefault(a, set()).add(b)
    problems += facade_consumer_problems(root, 'python')
    cycle = find_cycle(folder_graph)
    if cycle:
        problems.append('folders include each other in a cycle: ' + ' -> '.join(cycle))
    for p in problems:
        print(p)
    if not problems:
        print('layering holds')
    return 1 if problems else 0


if __name__ == '__main__':
    if len(sys.argv) != 2:
        print('usage: layering.py SOURCE_DIR', file=sys.stderr)
        sys.exit(2)
    sys.exit(main(sys.argv[1]))
