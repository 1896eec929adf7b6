#!/usr/bin/env bash
# test_bad_inputs.sh - the bad inputs of tests/bad-inputs/MANIFEST (configs of
# every kind, corrupt/truncated/foreign/wrong-kind HDF5 files): each exits 2
# with its message and writes nothing. Usage: test_bad_inputs.sh BUILD SRC
set -u
exec bash "$(dirname "$0")/run_bad_inputs.sh" "$1/propcond" "$2"
