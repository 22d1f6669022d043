#!/usr/bin/env bash
# Benchmark (not a test): the reference DEM codes on the paper's settled bed, side by side.
# LIGGGHTS 3.8 (Debian liggghts) and LAMMPS gran/hertz/history (Debian lammps), the paper's
# contact parameters, dt = 1.25e-6 s, skin 1.2e-4 m, neighbour check every step; the settled bed
# and the same bed agitated (rms 0.3 m/s); 1 and 2 MPI processes. See bench/lammps/in.bed_timed
# and bench/liggghts/in.bed_timed for the parameter mapping.
#
#   pipelines/bench-dem-reference.sh [--work DIR] [--steps N] [--np "1 2"] [--repeat R] [--reuse-bed]
#                                    [--skip-fluidbed] [--no-install]
#
# Steps: install the packages if missing (apt-get, needs root); insert 30,250 spheres at random
# (bench/lammps/insert_bed.py); settle them (bench/lammps/in.pack_and_settle, 2 processes, a few
# minutes on an idle 2-core machine); export bed.txt, bed.data, bed_agitated.data, state.h5,
# state_agitated.h5 (bench/export_state.py, /usr/bin/python3 + h5py); run the timed cases; print
# a table. Generated files stay in the work directory (default: a new mktemp dir, kept, printed).
# --reuse-bed skips insertion and settling when WORK/bed.dump exists. --repeat R (default 2) runs
# the whole set of cases R times, round-robin, and tabulates each case's fastest run: the machines
# here share memory bandwidth with other tenants, and their speed drifts by ~20 % over minutes,
# so cases timed minutes apart are only comparable as best-of-R.
# Ours runs with OMP_WAIT_POLICY=active (threads spin between parallel regions, as MPI ranks
# poll while they wait); set OMP_WAIT_POLICY to override.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
work=${WORK_DIR:-}
steps=2000
nps="1 2"
repeat=2
reuse=0
skipfb=()
install=1
while [[ $# -gt 0 ]]; do
  case $1 in
    --work) work=$2; shift 2 ;;
    --steps) steps=$2; shift 2 ;;
    --np) nps=$2; shift 2 ;;
    --repeat) repeat=$2; shift 2 ;;
    --reuse-bed) reuse=1; shift ;;
    --skip-fluidbed) skipfb=(--skip-fluidbed); shift ;;
    --no-install) install=0; shift ;;
    -h|--help) sed -n '2,22p' "$0"; exit 0 ;;
    *) echo "unknown argument $1" >&2; exit 2 ;;
  esac
done
[[ -n $work ]] || work=$(mktemp -d /tmp/fbmr-demref.XXXXXX)
mkdir -p "$work"
echo "work directory: $work"

# ---- packages --------------------------------------------------------------------------------
if ! command -v liggghts >/dev/null || ! command -v lmp >/dev/null || ! command -v mpirun >/dev/null \
   || ! /usr/bin/python3 -c 'import h5py, numpy' 2>/dev/null; then
  if [[ $install == 1 ]]; then
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends liggghts lammps openmpi-bin python3-h5py python3-numpy
  else
    echo "missing liggghts / lmp / mpirun / python3-h5py and --no-install given" >&2; exit 1
  fi
fi
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=0
mpi=(mpirun --bind-to core)
echo "versions: $(liggghts -h 2>/dev/null | grep -m1 -o 'LIGGGHTS-PUBLIC [0-9.]*'); LAMMPS $(lmp -h | grep -m1 -o '[0-9]* [A-Z][a-z]* 20[0-9]*[^-]*'); $(mpirun --version | head -1)"
echo "debian: $(dpkg-query -W -f '${Package} ${Version}; ' liggghts lammps openmpi-bin 2>/dev/null)"

# ---- bed -------------------------------------------------------------------------------------
if [[ $reuse == 1 && -s $work/bed.dump ]]; then
  echo "reusing $work/bed.dump"
else
  /usr/bin/python3 "$here/bench/lammps/insert_bed.py" "$work/insert.data"
  echo "settling (load: $(cut -d' ' -f1-3 /proc/loadavg)) ..."
  t0=$(date +%s)
  (cd "$work" && "${mpi[@]}" -np 2 lmp -in "$here/bench/lammps/in.pack_and_settle" -log settle.log -screen none \
     -var datain insert.data -var dumpout bed.dump -var dataout settled.data -var softout soft.data)
  echo "settled in $(( $(date +%s) - t0 )) s wall"
  grep '^SETTLE' "$work/settle.log"
fi
/usr/bin/python3 "$here/bench/export_state.py" "$work/bed.dump" "$work" "${skipfb[@]}"

# ---- timed runs ------------------------------------------------------------------------------
runs=()
for rep in $(seq "$repeat"); do
for bed in settled agitated; do
  data=bed.data; [[ $bed == agitated ]] && data=bed_agitated.data
  state=state.h5; [[ $bed == agitated ]] && state=state_agitated.h5
  codes="liggghts lammps"
  [[ ${#skipfb[@]} -eq 0 && -x $here/build/bin/dem_bench ]] && codes="fluidbed liggghts lammps"
  for code in $codes; do
    for np in $nps; do
      exe=lmp; in=$here/bench/lammps/in.bed_timed
      [[ $code == liggghts ]] && { exe=liggghts; in=$here/bench/liggghts/in.bed_timed; }
      log=$work/timed_${code}_${bed}_np${np}_r${rep}.log
      load=$(cut -d' ' -f1 /proc/loadavg)
      if [[ $code == fluidbed ]]; then  # ours: same bed, same steps; np = OpenMP threads
        OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-active} "$here/build/bin/dem_bench" "$work/$state" --steps "$steps" --threads "$np" \
          --scene "$here/scenes/paper.toml" >"$log"
      else
      (cd "$work" && "${mpi[@]}" -np "$np" "$exe" -in "$in" -log "$log" -screen none \
         -var data "$data" -var steps "$steps" -var label "$bed")
      fi
      echo "load1=$load" >>"$log"
      runs+=("$code $np $bed $log")
      echo "done: $code np=$np $bed run $rep (load before $load)"
    done
  done
done
done

# ---- table -----------------------------------------------------------------------------------
printf '%s\n' "${runs[@]}" | /usr/bin/python3 -c '
import re, sys
rows = []
best = {}  # (code, np, bed) -> the log of its fastest run
for line in sys.stdin:
    code, np_, bed, log = line.split()
    m = re.search(r"Loop time of ([0-9.eE+-]+)", open(log).read())
    t = float(m.group(1)) if m else float("inf")
    key = (code, np_, bed)
    if key not in best or t < best[key][0]: best[key] = (t, log)
for (code, np_, bed), (_, log) in best.items():
    text = open(log).read()
    m = re.search(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", text)
    if not m:
        rows.append((code, np_, bed, "FAILED", "", "", "", "", "", "")); continue
    t, steps, atoms = float(m.group(1)), int(m.group(3)), int(m.group(4))
    part = {}
    # LAMMPS: "Pair    | min | avg | max | %varavg | %total"; LIGGGHTS: "Pair  time (%) = t (pct)"
    for name, key in (("Pair", "pair"), ("Neigh", "neigh"), ("Comm", "comm"), ("Modify", "modify"),
                      ("Output", "output"), ("Outpt", "output"), ("Other", "other")):
        a = re.search(r"^%s\s*\|\s*\S*\s*\|\s*([0-9.eE+-]+)" % name, text, re.M)
        b = re.search(r"^%s\s+time \(%%\) = ([0-9.eE+-]+)" % name, text, re.M)
        c = re.search(r"^%s\s*\|\s*\|\s*([0-9.eE+-]+)" % name, text, re.M)
        v = a or b or c
        if v: part[key] = part.get(key, 0.0) + float(v.group(1))
    other = part.get("other", 0.0) + part.get("modify", 0.0) + part.get("output", 0.0)
    load = re.search(r"load1=(\S+)", text).group(1)
    pct = lambda x: "%.0f%%" % (100.0 * x / t)
    rows.append((code, np_, bed, "%.3g" % (atoms * steps / t), "%.2f" % t, pct(part.get("pair", 0)),
                 pct(part.get("neigh", 0)), pct(part.get("comm", 0)), pct(other), load))
hdr = ("code", "procs", "bed", "particle-steps/s", "loop s", "pair", "neigh", "comm", "other", "load1")
w = [max(len(str(r[i])) for r in rows + [hdr]) for i in range(len(hdr))]
for r in [hdr] + rows:
    print("  ".join(str(x).ljust(w[i]) for i, x in enumerate(r)))
print("(best of the repeats; other = modify (walls, gravity, integration) + output + other; load1 = 1-min load average before that run)")
' | tee "$work/table.txt"
echo "logs and table in $work"
