"""Entry point of the `avar` command-line tool.

Every module `avar_ros.cli.<topic>` that defines `register(commands, bench)` adds its subcommands:
`commands` is the top-level subparsers object, `bench` the one of `avar bench`. Heavy imports
(torch, spaCy) happen inside the command handlers, so `avar --help` stays fast.
"""
import argparse
import importlib
import pkgutil
import sys

import avar_ros.cli


def command_group(commands, name: str, help_text: str):
    """Return the subparsers of command group `name` (`avar evaluate ...`), creating it once.

    Several modules add to one group (`avar evaluate audio`, `avar evaluate vision`): each calls
    this with the top-level `commands`, so whichever registers first creates the group.
    """
    groups = vars(commands).setdefault('avar_groups', {})
    if name not in groups:
        parser = commands.add_parser(name, help=help_text)
        groups[name] = parser.add_subparsers(dest=f'{name}_command', required=True)
    return groups[name]


def build_parser() -> argparse.ArgumentParser:
    """Return the parser with every command module registered."""
    parser = argparse.ArgumentParser(prog='avar', description=__doc__.splitlines()[0])
    commands = parser.add_subparsers(dest='command', required=True)
    bench_parser = commands.add_parser('bench', help='benchmarks whose figures go into the README')
    bench = bench_parser.add_subparsers(dest='bench_command', required=True)
    for info in sorted(pkgutil.iter_modules(avar_ros.cli.__path__), key=lambda m: m.name):
        module = importlib.import_module(f'avar_ros.cli.{info.name}')
        if hasattr(module, 'register'):
            module.register(commands, bench)
    return parser


def main(argv=None) -> int:
    """Parse `argv` and run the chosen command's handler (`args.handler(args)`)."""
    args = build_parser().parse_args(argv)
    try:
        return int(args.handler(args) or 0)
    except KeyboardInterrupt:
        return 130
    except (ValueError, FileNotFoundError) as err:
        print(f'avar {args.command}: error: {err}', file=sys.stderr)
        return 2


if __name__ == '__main__':
    sys.exit(main())
