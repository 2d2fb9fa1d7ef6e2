#!/usr/bin/env bash
# `snakemake --lint`, failing on any finding but the one that is deliberate here: rules
# name no conda environment or container, because the workflow runs in the pip
# environment of requirements.txt (README, "Set-up"), where the jobs find `sphshock`.
# (snakemake --lint exits 1 whenever it finds anything, so its findings are read instead.)
set -uo pipefail
cd "$(dirname "$0")/.."
out=$(snakemake --lint 2>&1)
status=$?
findings=$(grep -E '^\s+\* ' <<<"$out")
if [ "$status" -ne 0 ] && [ -z "$findings" ]; then
    echo "$out"
    echo "snakemake --lint failed without findings (exit $status)" >&2
    exit 1
fi
unexpected=$(grep -v 'Specify a conda environment or container' <<<"$findings")
if [ -n "$unexpected" ]; then
    echo "$out"
    echo "snakemake --lint: findings besides the deliberate conda/container one:" >&2
    echo "$unexpected" >&2
    exit 1
fi
echo "snakemake --lint: no findings but the deliberate one ($(grep -c . <<<"$findings") rules" \
     "name no conda environment or container)"
