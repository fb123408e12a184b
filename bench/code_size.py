"""Size of the code: files and lines per module of the Python packages (tests apart), and the
longest functions. Run on two commits to compare them:

    python bench/code_size.py                 # this tree
    git worktree add /tmp/old REV && python bench/code_size.py /tmp/old   # another commit
"""

import ast
import pathlib
import sys

ROOT = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else pathlib.Path(__file__).parents[1]
PACKAGES = ("jump_stack_pkg/jump_stack_pkg", "jump_design_pkg/jump_design_pkg",
            "jump_sim_pkg/jump_sim_pkg")


def functions(tree: ast.AST, path: str):
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            yield node.end_lineno - node.lineno + 1, f"{path}:{node.lineno} {node.name}"


def main() -> None:
    longest, total_files, total_lines = [], 0, 0
    for package in PACKAGES:
        files = sorted((ROOT / package).rglob("*.py"))
        lines = 0
        for path in files:
            text = path.read_text()
            count = text.count("\n")
            lines += count
            longest += functions(ast.parse(text), str(path.relative_to(ROOT)))
            print(f"  {path.relative_to(ROOT)}: {count} lines")
        print(f"{package}: {len(files)} files, {lines} lines")
        total_files, total_lines = total_files + len(files), total_lines + lines
    msgs = sorted((ROOT / "jump_msgs_defs").glob("*/*.*"))
    print(f"jump_msgs_defs: {len(msgs)} interface files")
    print(f"all: {total_files} Python files, {total_lines} lines")
    print("longest functions:")
    for size, name in sorted(longest, reverse=True)[:5]:
        print(f"  {size} lines: {name}")


if __name__ == "__main__":
    main()
