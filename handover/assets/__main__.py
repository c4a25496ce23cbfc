"""``python -m handover.assets build [--out DIR] [--visual]``: regenerate the USD layers."""

from __future__ import annotations

import argparse
from pathlib import Path

from handover.assets.build import ASSETS_DIR, build


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="python -m handover.assets", description=__doc__)
    commands = parser.add_subparsers(dest="command", required=True)
    cmd = commands.add_parser("build", help="convert the composed menagerie robots and the objects to USD")
    cmd.add_argument("--out", type=Path, default=ASSETS_DIR, help=f"output folder (default {ASSETS_DIR})")
    cmd.add_argument("--visual", action="store_true", help="also write render meshes to <out>/visual/")
    args = parser.parse_args(argv)
    for path in build(args.out, visual=args.visual):
        print(path)


if __name__ == "__main__":
    main()
