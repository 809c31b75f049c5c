#!/usr/bin/env bash
# The tolerance check of a change that is exact only to round-off (issue 20):
# two campaign.csv files of the same protocol and seed, row by row (scenario,
# run). Exact agreement is asked of what the benchmark table is made of:
# falsified or not, simulations to the first violation, class, violations in
# the run's budget; the best rho and the largest saturation ratio are compared
# to a tolerance (default 1e-3, absolute; an empty field, a value that was not
# finite, equals only an empty field). Prints every row that differs and the
# largest differences; exits 1 if a row differs beyond that, 2 if a file lacks
# a column.
#
#   scripts/compare_campaigns.sh OLD/campaign.csv NEW/campaign.csv [RHO_TOL]
set -euo pipefail
if [ $# -lt 2 ]; then
  sed -n '2,10p' "$0" >&2
  exit 2
fi
for f in "$1" "$2"; do
  [ -r "$f" ] || { echo "compare_campaigns: cannot read $f" >&2; exit 2; }
done
awk -F, -v tol="${3:-1e-3}" -v old="$1" -v new="$2" '
  FNR == 1 {
    ++file
    for (i = 1; i <= NF; ++i) col[file, $i] = i
    split("scenario run falsified simulations classification violations best_robustness max_saturation_ratio", need, " ")
    for (i in need)
      if (!((file, need[i]) in col)) {
        printf "compare_campaigns: %s has no column %s\n", FILENAME, need[i] > "/dev/stderr"
        exit_code = 2
        exit 2
      }
    next
  }
  function v(name) { return $(col[file, name]) }
  function abs(x) { return x < 0 ? -x : x }
  # |a - b| of two fields; an empty field (a value that was not finite) equals
  # only an empty field: infinite difference otherwise.
  function diff(a, b) {
    if (a == "" || b == "") return a == b ? 0 : "inf" + 0
    return abs(a - b)
  }
  {
    key = v("scenario") " run " v("run")
    row = v("falsified") " " v("simulations") " " v("classification") " " v("violations")
    if (file == 1) {
      o_row[key] = row; o_rho[key] = v("best_robustness"); o_sat[key] = v("max_saturation_ratio")
      order[++n] = key
    } else {
      n_row[key] = row; n_rho[key] = v("best_robustness"); n_sat[key] = v("max_saturation_ratio")
    }
  }
  END {
    if (exit_code) exit exit_code
    bad = 0; same = 0; worst_rho = 0; worst_sat = 0
    for (i = 1; i <= n; ++i) {
      k = order[i]
      if (!(k in n_row)) { print k ": missing in " new; ++bad; continue }
      d_rho = diff(o_rho[k], n_rho[k]); d_sat = diff(o_sat[k], n_sat[k])
      if (d_rho > worst_rho) { worst_rho = d_rho; worst_rho_at = k }
      if (d_sat > worst_sat) { worst_sat = d_sat; worst_sat_at = k }
      if (o_row[k] != n_row[k] || d_rho > tol || d_sat > tol) {
        printf "%s: falsified, simulations, class, violations %s -> %s; rho %s -> %s\n",
               k, o_row[k], n_row[k], o_rho[k], n_rho[k]
        ++bad
      } else if (o_rho[k] == n_rho[k]) {
        ++same
      }
    }
    for (k in n_row) if (!(k in o_row)) { print k ": missing in " old; ++bad }
    printf "%d rows, %d differ beyond the tolerance %s; rho equal as printed in %d; largest |d rho| %g (%s), |d saturation| %g (%s)\n",
           n, bad, tol, same, worst_rho, worst_rho_at, worst_sat, worst_sat_at
    exit bad > 0
  }' "$1" "$2"
