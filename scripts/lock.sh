#!/usr/bin/env bash
# The two locks, from pyproject.toml (pip-tools' pip-compile, every package pinned, with
# hashes): requirements.txt the runtime (the package and its extra "workflow"), what the
# sweep installs; requirements-dev.txt that and the extras test, dev and docs, held to the
# runtime's versions. Keeps the versions already locked (pass --upgrade to move them).
set -euo pipefail
cd "$(dirname "$0")/.."
compile=(pip-compile --quiet --generate-hashes --allow-unsafe --strip-extras --no-emit-index-url
    --no-emit-find-links --custom-compile-command scripts/lock.sh "$@")
"${compile[@]}" --extra workflow -o requirements.txt pyproject.toml
"${compile[@]}" --extra workflow --extra test --extra dev --extra docs \
    --constraint requirements.txt -o requirements-dev.txt pyproject.toml
