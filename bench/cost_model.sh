#!/usr/bin/env bash
# The cost model of a bake (issue 14), measured on this machine, for sizing a farm job:
#   bench/cost_model.sh [--quick]
# 1. per_sample: each sample scene's set-up (mesh import, pilot pass: a bake with one photon per
#    sample) and its cost per light sample (a shard of about 4 samples at the scene's photons),
#    and so the whole bake's predicted time;
# 2. photons / rays: the cost of one shard of 4 samples against photons (the analytic ball and the
#    bunny mesh) and against rays (a wavefront asset), with a least-squares line;
# 3. shards: one asset baked by bake-all in 1, 2 and 4 local shards (-j 1 / 2 / 2), wall seconds;
#    and the balance of 4 shards (each baked alone, one after another).
# Output: out/bench/cost_*.csv and a summary on stdout. Seconds are wall seconds of whole commands.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
B=${CAUSTICA_BUILD_DIR:-$ROOT/build}/bin/caustica
QUICK=0; [ "${1:-}" = --quick ] && QUICK=1
OUT=$ROOT/out/bench; W=$OUT/cost; mkdir -p "$W"
secs() { local s=$(date +%s.%N); "$@" > "$W/last.log" 2>&1 || { cat "$W/last.log" >&2; return 1; }; echo "$(date +%s.%N) - $s" | bc; }
samples_of() { sed -n 's/.*baked \([0-9]*\) light samples.*/\1/p' "$W/last.log" | head -1; }

# 1. Per light sample, per scene.
echo "scene,volume,samples,setup_s,per_sample_s,predicted_bake_s" > "$OUT/cost_per_sample.csv"
for scene in samples/*.json; do
  name=$(basename "$scene" .json)
  vol=$(python3 -c "import json; print(json.load(open('$scene'))['bake'].get('volume', {}).get('type', 'grid'))")
  if [ "$vol" = wavefront ]; then
    # A wavefront traces rays, not photons: set-up and the sample count from shard 1 of very many
    # (sample 0 alone), less one sample's cost measured below.
    setup=$(secs "$B" bake "$scene" -o "$W/x.caustic" --quiet --shard 1/1000000)
    n=$(sed -n "s/.*shard 1\/1000000: 1 of the bake's \([0-9]*\) light samples.*/\1/p" "$W/last.log")
  else
    setup=$(secs "$B" bake "$scene" -o "$W/x.caustic" --quiet --photons 1)
    n=$(samples_of)
  fi
  k=$(( n / 4 > 1 ? n / 4 : 1 ))                 # shard 1/k holds about 4 samples
  t=$(secs "$B" bake "$scene" -o "$W/x.caustic" --quiet --shard 1/$k)
  m=$(sed -n 's/.*shard 1\/[0-9]*: \([0-9]*\) of.*/\1/p' "$W/last.log")
  if [ "$vol" = wavefront ] && [ "$m" -gt 1 ]; then per=$(echo "scale=4; ($t - $setup) / ($m - 1)" | bc); setup=$(echo "scale=3; $setup - $per" | bc)
  else per=$(echo "scale=4; ($t - $setup) / $m" | bc); fi
  echo "$name,$vol,$n,$setup,$per,$(echo "scale=1; $setup + $n * $per" | bc)" >> "$OUT/cost_per_sample.csv"
  echo "[cost] $name ($vol): $n samples, set-up $setup s, $per s a sample"
done

# 2. Against photons and rays: shard 1/k of about 4 samples.
echo "scene,photons_or_rays,samples,seconds" > "$OUT/cost_photons.csv"
if [ $QUICK = 1 ]; then P="100000 400000"; R="128 256"; else P="100000 400000 1600000"; R="128 256 512"; fi
for scene in samples/glass_sphere_viewer.json samples/glass_bunny.json; do
  for p in $P; do
    t=$(secs "$B" bake "$scene" -o "$W/x.caustic" --quiet --photons $p --shard 1/10)
    m=$(sed -n 's/.*shard 1\/10: \([0-9]*\) of.*/\1/p' "$W/last.log")
    echo "$(basename "$scene" .json),$p,$m,$t" >> "$OUT/cost_photons.csv"
  done
done
for r in $R; do
  python3 -c "import json; s=json.load(open('samples/glass_bunny_wavefront.json')); s['caster']['mesh']='$ROOT/samples/meshes/bunny.obj'; s['bake']['volume']['rays']=$r; json.dump(s, open('$W/wave.json','w'))"
  t=$(secs "$B" bake "$W/wave.json" -o "$W/x.caustic" --quiet --shard 1/40)
  m=$(sed -n 's/.*shard 1\/40: \([0-9]*\) of.*/\1/p' "$W/last.log")
  echo "glass_bunny_wavefront,$r,$m,$t" >> "$OUT/cost_photons.csv"
done
python3 - "$OUT/cost_photons.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
for scene in sorted({r['scene'] for r in rows}):
    pts = [(float(r['photons_or_rays']) ** (2 if 'wavefront' in scene else 1), float(r['seconds']) / float(r['samples'])) for r in rows if r['scene'] == scene]
    n = len(pts); mx = sum(p for p, _ in pts) / n; my = sum(t for _, t in pts) / n
    sxx = sum((p - mx) ** 2 for p, _ in pts); b = sum((p - mx) * (t - my) for p, t in pts) / sxx; a = my - b * mx
    unit = 'rays^2' if 'wavefront' in scene else 'photons'
    print(f"[cost] {scene}: seconds a sample = {a:.3f} + {b * 1e6:.3f} per million {unit} (points: " +
          ", ".join(f"{p:.0f}: {t:.3f}" for p, t in pts) + ")")
PY

# 3. Local shards (2 cores: a single bake already runs both).
scene=samples/glass_bunny.json photons=$([ $QUICK = 1 ] && echo 100000 || echo 200000)
python3 -c "import json; s=json.load(open('$scene')); s['caster']['mesh']='$ROOT/samples/meshes/bunny.obj'; s['bake']['photons']=$photons; json.dump(s, open('$W/bunny.json','w'))"
echo "shards,jobs,seconds" > "$OUT/cost_shards.csv"
for nj in "1 1" "2 2" "4 2"; do
  set -- $nj
  rm -f "$W/bunny.caustic" "$W/bunny.caustic.stamp"
  t=$(secs "$B" bake-all "$W/bunny.json" --shards $1 -j $2)
  echo "$1,$2,$t" >> "$OUT/cost_shards.csv"
  echo "[cost] bunny ($photons photons x 42 samples) in $1 local shards, -j $2: $t s"
done
for i in 1 2 3 4; do
  t=$(secs "$B" bake "$W/bunny.json" -o "$W/s$i.part" --quiet --shard $i/4)
  echo "[cost] bunny shard $i/4 alone: $t s"
done
