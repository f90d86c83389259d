#!/usr/bin/env bash
# `cmake --install` to a fresh prefix, then the installed programs on their own: no source path in
# the binaries, the installed smoke campaign runs, `campaign report` from another folder finds the
# installed report scripts, and the installed Python package finds the installed `campaign`.
# Usage: test_install.sh SOURCE_DIR BUILD_DIR WORK_DIR   (WORK_DIR is emptied; the campaign it
# leaves in WORK_DIR/smoke is what the package and browser tests read)
set -euo pipefail
src=$(realpath "$1") build=$(realpath "$2") work=$3
fail() { echo "test_install: $*" >&2; exit 1; }

rm -rf "$work" && mkdir -p "$work" && work=$(realpath "$work")
prefix=$work/prefix
cmake --install "$build" --prefix "$prefix" >/dev/null

for f in bin/dem bin/campaign share/gouge/reports/make_report.py share/gouge/reports/regime.py \
         share/gouge/campaigns/smoke.json share/gouge/campaigns/scenes/smoke.json \
         share/gouge/campaigns/fidelity/seed2.json share/doc/gouge/LICENSE; do
    [ -e "$prefix/$f" ] || fail "$prefix/$f: not installed"
done
package=$(ls -d "$prefix"/lib/python3*/dist-packages 2>/dev/null | head -n 1)
[ -f "$package/gouge/__init__.py" ] || fail "$prefix/lib/python3*/dist-packages/gouge: not installed"

for exe in "$prefix/bin/dem" "$prefix/bin/campaign"; do
    for tree in "$src" "$build"; do
        if grep -q -a -F "$tree" "$exe"; then
            fail "$exe: holds the path $tree ($(grep -a -o -F "$tree" "$exe" | head -n 1))"
        fi
    done
done

# The installed programs alone: nothing of the source or build tree on the way.
clean_env=(env -u GOUGE_REPORTS -u GOUGE_CAMPAIGN -u PYTHONPATH PATH=/usr/bin:/bin)
mkdir -p "$work/elsewhere" && cd "$work/elsewhere"
"${clean_env[@]}" "$prefix/bin/campaign" run "$prefix/share/gouge/campaigns/smoke.json" \
    --workdir "$work/smoke" --jobs 2 > "$work/run.log" 2>&1 || { tail -n 5 "$work/run.log"; fail "campaign run failed"; }
"${clean_env[@]}" "$prefix/bin/campaign" report "$work/smoke" > "$work/report.log" 2>&1 \
    || { tail -n 5 "$work/report.log"; fail "campaign report failed"; }
[ -s "$work/smoke/report/index.html" ] || fail "$work/smoke/report/index.html: not written"
[ -s "$work/smoke/report/summary.json" ] || fail "$work/smoke/report/summary.json: not written"

# A report folder that is not there: one line naming it, exit 2.
set +e
err=$("${clean_env[@]}" GOUGE_REPORTS="$work/none" "$prefix/bin/campaign" report "$work/smoke" 2>&1)
code=$?
set -e
[ "$code" -eq 2 ] || fail "GOUGE_REPORTS=$work/none: exit $code, expected 2"
[[ "$err" == *"$work/none/make_report.py"* ]] || fail "GOUGE_REPORTS=$work/none: '$err' names no script"

# The installed package, found through PYTHONPATH, finds the installed campaign next to it.
found=$("${clean_env[@]}" PYTHONPATH="$package" /usr/bin/python3 -c \
    'import gouge, sys; c = gouge.Campaign(sys.argv[1]); t = c.thresholds(); print(gouge.campaign_binary(), len(t), len(c.runs()))' \
    "$work/smoke")
read -r exe thresholds runs <<< "$found"
[ "$exe" = "$prefix/bin/campaign" ] || fail "the installed package found $exe, not $prefix/bin/campaign"
[ "$thresholds" -gt 0 ] && [ "$runs" -gt 0 ] || fail "the installed package read $found"
echo "test_install: ok ($prefix: campaign run, report from $work/elsewhere, package -> $exe)"
