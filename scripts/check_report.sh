#!/usr/bin/env bash
# CI: `gearopt optimize configs/paper_case_d.toml` writes a report.html that headless Chromium renders with
# every plot visible (scripts/check_report.py: no console error, nothing loaded from outside the page, every
# figure decoded and its screenshot not blank); then the same run with the checks of the optimum
# (--reliability --harris --dynamics), whose page holds every kind of plot. The screenshots of both pages
# are kept in build/release/ (report-case-d.png, report-case-d-checks.png).
#   scripts/check_report.sh [GEAROPT_BINARY]
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build/release/gearopt}
shots=$(dirname "$bin")
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$bin" optimize configs/paper_case_d.toml --out "$out/plain" >/dev/null 2>"$out/plain.log" || { cat "$out/plain.log"; exit 1; }
python3 scripts/check_report.py "$out/plain/report.html" --min-figures 7 --screenshot "$shots/report-case-d.png"
"$bin" optimize configs/paper_case_d.toml --reliability --harris --dynamics --out "$out/checks" >/dev/null \
  2>"$out/checks.log" || { cat "$out/checks.log"; exit 1; }
python3 scripts/check_report.py "$out/checks/report.html" --min-figures 14 --screenshot "$shots/report-case-d-checks.png"
