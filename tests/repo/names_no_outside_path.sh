#!/bin/sh
# The repository is the product: no tracked file may name a path outside it
# (an engineer's checkout, a reference folder beside the repository). Run from
# the source tree; skipped (exit 77) where it is not a git checkout.
cd "$1" || exit 1
git rev-parse --is-inside-work-tree >/dev/null 2>&1 || exit 77
pattern='/wo''rk/|\.\./sha''red/|sha''red/(paper|notes)/'
if git grep -nE "$pattern" -- . ; then
  echo "the files above name a path outside the repository" >&2
  exit 1
fi
exit 0
