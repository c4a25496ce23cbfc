#!/usr/bin/env bash
# A GPU call carries the working tree, 64 MiB at most, and docs/results is nearly all of it (the GPU needs none
# of it but go.sh and the checkpoints a run resumes from).
#   bash docs/results/slim.sh on [KEEP...]  commit, on a new branch gpu-slim from HEAD, the tree without
#                                           docs/results but go.sh, this script and the KEEP paths, and switch to it
#   bash docs/results/slim.sh off           switch back to the branch it came from and delete gpu-slim
# Untracked files travel as ever: ignore large ones in .git/info/exclude first. A run's recorded git revision is
# then gpu-slim's commit, whose code is HEAD's.
set -eu
cd "$(git rev-parse --show-toplevel)"
from_file=.git/slim-from
case ${1:?on|off} in
on)
  shift
  [ ! -f "$from_file" ] || { echo "slim.sh: already on gpu-slim, from $(cat "$from_file")" >&2; exit 1; }
  git diff --quiet HEAD || { echo "slim.sh: commit or stash the tracked changes first" >&2; exit 1; }
  git branch --show-current > "$from_file"
  git switch -q -c gpu-slim
  git rm -r -q docs/results
  git checkout "$(cat "$from_file")" -- docs/results/go.sh docs/results/slim.sh "$@"
  git commit -q -m "gpu-slim: the tree a GPU call carries (temporary branch, docs/results/slim.sh)"
  ;;
off)
  [ -f "$from_file" ] || { echo "slim.sh: not on gpu-slim (no $from_file)" >&2; exit 1; }
  git switch -q "$(cat "$from_file")"
  git branch -q -D gpu-slim
  rm "$from_file"
  ;;
esac
echo "on $(git branch --show-current): $(git ls-files -z | du -cb --files0-from=- | tail -1 | cut -f1) bytes tracked"
