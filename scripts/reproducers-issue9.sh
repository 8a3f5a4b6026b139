#!/usr/bin/env bash
# Issue 9 reproducers against a binary: each must end within 20 s and 2 GB, exit 0 with a
# finite result or 2/3/4 with a clear message, never 101 (panic).
# Usage: bash scripts/reproducers-issue9.sh [BINARY]   (default target/release/stallflutter)
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
bin="${1:-$root/target/release/stallflutter}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
base="$(cat cases/dos-santos-2017.toml)"
mut() { # name, sed expression
  printf '%s\n' "$base" | sed "$2" > "$tmp/$1.toml"
}
mut mass 's/^airfoil_mass_kg = 1.5 /airfoil_mass_kg = 1e-300 /'
mut density 's/^density_kg_m3 = 1.079/density_kg_m3 = 1e308/'
mut k1 's/^k1 = -0.135/k1 = 1e308/'
mut sound 's/^speed_of_sound_m_s = 340.0/speed_of_sound_m_s = 1e308/'
mut chord 's/^chord_m = 0.25/chord_m = 5e-324/'
mut eta 's/^eta = 0.965/eta = 1e308/'
mut ea 's/^elastic_axis = 0.25 /elastic_axis = 1e300 /'
mut poly 's/^coefficients = \[1.0, 0.0, 4.410919540229885\]/coefficients = [1e300, 1e300, 1e300]/'
mut step 's/^speed_step_m_s = 1.0/speed_step_m_s = 1e-300/'
mut step6 's/^speed_step_m_s = 1.0/speed_step_m_s = 1e-6/'
mut every 's/^output_every = 1/output_every = 1000000000/'
printf '%s\n' "$base" | sed 's/^law = "polynomial"/law = "polynomial"/' > "$tmp/x.toml"
# linear spring with an unknown key
printf '%s\n' "$base" | sed '0,/^law = "polynomial"/s//law = "linear"\nbogus = 3/' | sed '0,/^coefficients = /{/^coefficients = /d}' > "$tmp/linear-extra.toml"
# 3x3 damping
printf '%s\n' "$base" | sed -E 's/^damping = .*/damping = [[1.0, 0.0, 9.0], [0.0, 1.0, 9.0], [9.0, 9.0, 9.0]]/' > "$tmp/damp3.toml"
printf '%s\n' "$base" | sed -E 's/^damping = .*/damping = [[1.0], [0.0, 1.0]]/' > "$tmp/ragged.toml"
# positional simulation array
printf '%s\n' "$base" | awk 'BEGIN{skip=0} /^\[simulation/{skip=1;next} /^\[/{if(skip&&$0!~/^\[simulation/)skip=0} !skip{print}' > "$tmp/nosim.toml"
sed -i '1i simulation = [0.5, 0.25, 1, 0.5, 7, 8, 9]' "$tmp/nosim.toml"
# data files
for i in $(seq 0 199); do echo "$i,1.0,1.0"; done | sed "1i t_s,pitch_deg,plunge_mm" > "$tmp/flat.csv"
for i in $(seq 0 199); do if ((i%2)); then v=1e308; else v=-1e308; fi; echo "$i,$v,$v"; done | sed "1i t_s,pitch_deg,plunge_mm" > "$tmp/huge.csv"
printf 'theta_deg,moment_nm\n-1,-1e308\n-0.5,-1e308\n0.5,1e308\n1,1e308\n' > "$tmp/spring4.csv"
printf 't_s,pitch_deg,plunge_mm\n0,1,1\n' > "$tmp/onerow.csv"
cat > "$tmp/rows.txt" <<ROWS
flutter --json > /dev/full
simulate --speed 14 --json > /dev/full
case show > /dev/full
$tmp/mass.toml|flutter
$tmp/density.toml|flutter
$tmp/k1.toml|flutter
$tmp/sound.toml|flutter
$tmp/chord.toml|flutter
$tmp/eta.toml|flutter
$tmp/ea.toml|stability --speed 14
$tmp/poly.toml|flutter
$tmp/step.toml|flutter
$tmp/step6.toml|flutter
identify decay $tmp/flat.csv
identify decay $tmp/huge.csv
identify spring $tmp/spring4.csv --x theta_deg --f moment_nm --out $tmp/sp-out
flutter /dev/zero
simulate --speed 14 --duration 100000 --dt 0.001 --json
simulate --duration 2000 --speed 14 --json
reproduce --duration 1e9 --out $tmp/r1
reproduce --duration 1e308 --out $tmp/r2
pitching --mach 0.3 --k 1e-9 --mean 10 --amplitude 5
pitching --mach 0.3 --k 0.1 --mean 10 --amplitude 0 --json
measured bifurcation $tmp/huge.csv --speed 10 --out $tmp/mb
measured spectra $tmp/huge.csv --speed 10 --out $tmp/ms
reproduce --speed-step 5 --duration 2 --out $tmp/r3
$tmp/linear-extra.toml|case check
$tmp/damp3.toml|case check
$tmp/ragged.toml|case check
$tmp/nosim.toml|case check
simulate --speed 14 --duration 200 --dt 0.01
simulate --speed 14 --duration 200 --dt 0.1
$tmp/every.toml|simulate --speed 14
identify decay $tmp/onerow.csv
simulate --speed 14 --out cases/dos-santos-2017.toml
ROWS
printf '| command | exit | message | time (s) | peak RSS (MB) |\n|---|---|---|---|---|\n'
while IFS= read -r row; do
  if [[ "$row" == *"|"* ]]; then
    case_file="${row%%|*}"; cmd="${row#*|}"
    set -- $cmd; sub="$1"; shift
    if [[ "$sub" == case ]]; then argv=(case "$1" "$case_file"); else argv=("$sub" "$case_file" "$@"); fi
    label="$(basename "$case_file") $cmd"
  else
    redirect=""
    if [[ "$row" == *"> /dev/full" ]]; then redirect=/dev/full; row="${row% > /dev/full}"; fi
    read -r -a argv <<< "$row"
    label="$row${redirect:+ > /dev/full}"
  fi
  out="${redirect:-$tmp/stdout}"
  /usr/bin/time -f '%e %M' -o "$tmp/time" timeout 20 "$bin" "${argv[@]}" > "$out" 2> "$tmp/stderr"
  rc=$?
  read -r secs kb < <(tail -1 "$tmp/time")
  msg="$(grep -v '^Command\|^\s' "$tmp/stderr" | head -1 | cut -c1-160)"
  [[ -z "$msg" ]] && msg="$(head -c 120 "$tmp/stdout" 2>/dev/null | tr '\n' ' ')"
  printf '| `%s` | %s | %s | %s | %.0f |\n' "${label//$tmp\//}" "$rc" "${msg//|/\\|}" "$secs" "$((kb/1024))"
  redirect=""
done < "$tmp/rows.txt"
