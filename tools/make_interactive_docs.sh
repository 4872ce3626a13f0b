#!/usr/bin/env bash
# Regenerates docs/interactive.md: the interactive configuration against the reference, per scene
# and per pass, on a still camera and on moving ones (an orbit and a fly-through), each row one
# `hybrid bench SCENE --size 640x360 --frames 10 [--path P] --compare quality=reference` run (the
# reference timed in the same process, and every timed frame compared with the reference render
# at its camera); plus the configuration's parts one at a time (speed against error, plotted).
# Each run is repeated and the fastest kept: the machines are shared and noisy.
# Usage: tools/make_interactive_docs.sh [BUILD_DIR] [REPEATS]
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
repeats="${2:-3}"
out="$here/docs/interactive"
mkdir -p "$out"
cmake --build "$build" --target hybrid -j"$(nproc)" >/dev/null
export HYBRID_CACHE_DIR="$out/cache"

# The fastest of $repeats runs of one bench (its JSON to $1).
bench() {
  local dest="$1"
  shift
  local best=""
  for _ in $(seq "$repeats"); do
    "$build/hybrid" bench "$@" --size 640x360 --frames 10 --json > "$dest.try"
    if [ -z "$best" ] || /usr/bin/python3 -c "import json,sys; a,b=(json.load(open(p))['total_ms'] for p in sys.argv[1:]); sys.exit(0 if a < b else 1)" "$dest.try" "$dest"; then
      mv "$dest.try" "$dest"
      best=1
    fi
  done
  rm -f "$dest.try"
}

for scene in default helmet; do
  for path in still orbit:30 fly:2; do
    name="${scene}_${path%%:*}"
    echo "make_interactive_docs: $name" >&2
    args=()
    [ "$path" != still ] && args=(--path "$path")
    bench "$out/$name.json" "$here/content/scenes/$scene.json" "${args[@]}" --compare quality=reference
  done
done
# The parts: each one changed from the interactive configuration, still and orbiting.
parts=("interactive:" "no cone prepass:--set sdf.cone_prepass=off" "no temporal reuse:--set temporal.reuse=off"
       "render scale 0.25:--set render.scale=0.25" "render scale 1 (cone only):--set render.scale=1")
for i in "${!parts[@]}"; do
  set -- ${parts[$i]#*:}
  for path in still orbit:30; do
    echo "make_interactive_docs: part $i $path" >&2
    args=()
    [ "$path" != still ] && args=(--path "$path")
    bench "$out/part${i}_${path%%:*}.json" "$here/content/scenes/default.json" "${args[@]}" "$@"
  done
done

# The meshes' distance fields (what the lighting rays see of the meshes): with against without;
# in interactive also without the light maps and the reflection rays' step cap in a field.
for quality in reference interactive; do
  echo "make_interactive_docs: mesh fields $quality" >&2
  bench "$out/fields_$quality.json" "$here/content/scenes/helmet.json" --set quality=$quality --compare mesh.distance_fields=false
done
echo "make_interactive_docs: mesh fields interactive, marched" >&2
bench "$out/fields_marched.json" "$here/content/scenes/helmet.json" --set quality=interactive --set mesh.light_map=off \
  --set reflection.mesh_steps=4096 --compare mesh.distance_fields=false
bench "$out/fields_marched_still.json" "$here/content/scenes/helmet.json" --set mesh.light_map=off \
  --set reflection.mesh_steps=4096 --compare quality=reference
bench "$out/fields_marched_moving.json" "$here/content/scenes/helmet.json" --path fly:2 --set mesh.light_map=off \
  --set reflection.mesh_steps=4096 --compare quality=reference

# The lighting's tiles (lighting.tiles): each tile drawn with the variant of the lighting shader it
# needs, against one shader for every pixel.
for scene in default helmet; do
  echo "make_interactive_docs: lighting tiles $scene" >&2
  bench "$out/tiles_$scene.json" "$here/content/scenes/$scene.json" --compare lighting.tiles=false
done
echo "make_interactive_docs: lighting tiles course" >&2
bench "$out/tiles_course.json" "$here/content/game/course.json" --compare lighting.tiles=false

# The shipped course, played: the scripted run that wins it, every 10th frame also drawn in the
# reference configuration (demo --reference). One run: its frames are the game's own.
# (Also repeated, the run with the least GPU median kept: the reference's time in the same run,
# printed beside it, tells the machine's state.)
echo "make_interactive_docs: the course, played" >&2
rm -f "$out/course_played.jsonl"
for _ in $(seq "$repeats"); do
  "$build/hybrid" demo "$here/content/game/course.json" --headless --script "$here/content/game/course_run.json" \
    --frames 140 --fixed-dt 0.05 --size 640x360 --reference 10 --log "$out/course_try.jsonl" --out "$out/course_played.png" \
    | head -2 > "$out/course_try.txt"
  if [ ! -f "$out/course_played.jsonl" ] || /usr/bin/python3 -c "
import json, sys
def median(p):
    v = sorted(json.loads(l)['gpu_ms'] for l in open(p))
    return v[len(v) // 2]
sys.exit(0 if median(sys.argv[1]) < median(sys.argv[2]) else 1)" "$out/course_try.jsonl" "$out/course_played.jsonl"; then
    mv "$out/course_try.jsonl" "$out/course_played.jsonl"
    mv "$out/course_try.txt" "$out/course_played.txt"
  fi
done
rm -f "$out/course_try.jsonl" "$out/course_try.txt"

/usr/bin/python3 - "$out" "${parts[@]}" > "$here/docs/interactive.md.tmp" <<'PY'
import json, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

out, parts = sys.argv[1], [p.split(":")[0] for p in sys.argv[2:]]
def load(name):
    return json.load(open(f"{out}/{name}.json"))
def psnr(j, key):
    v = j.get("psnr_db", {}).get(key)
    return "exact" if v is None and "psnr_db" in j else "—" if v is None else f"{v:.1f}"

print("# The interactive configuration\n")
print("Generated by `tools/make_interactive_docs.sh` (do not edit). Each row is one `hybrid bench SCENE --size "
      "640x360 --frames 10 [--path P] --compare quality=reference` run, the fastest of several (the machine is "
      "shared): GPU milliseconds per frame (median of the timed frames, from timestamp queries), the reference "
      "configuration timed in the same process (its frames interleaved with the interactive ones), and the PSNR of every timed frame's 8-bit sRGB image against "
      "the reference render at that frame's camera (worst and mean). Still: the camera stands after the "
      "warm-up (one frame per phase of the sampled grid); orbit:30 turns it 30 degrees about its target over "
      "the ten frames, fly:2 moves it 2 m towards it.\n")
print("Interactive = `quality=interactive`: the SDF march and the lighting rays on a quarter of the output's "
      "pixels each frame (render scale 0.5, the sampled pixel of each 2x2 block cycling in Bayer order), "
      "the rest from the reprojected history or the neighbouring samples (temporal pass), primary rays "
      "starting where a cone per 8x8 pixels found no surface (cone prepass).\n")
print("| scene | camera | reference ms | interactive ms | speed-up | PSNR worst dB | PSNR mean dB |")
print("|---|---|---|---|---|---|---|")
device = ""
for scene in ["default", "helmet"]:
    for path in ["still", "orbit", "fly"]:
        j = load(f"{scene}_{path}")
        device = j["device"]
        base = j["compare"]["baseline"]
        print(f"| {scene} | {j['path']} | {base['total_ms']:.1f} | {j['total_ms']:.1f} | "
              f"{base['total_ms'] / j['total_ms']:.2f}x | {psnr(j, 'worst')} | {psnr(j, 'mean')} |")
print(f"\nDevice: {device}.\n")

print("## Per pass (still camera), milliseconds\n")
names = []
for scene in ["default", "helmet"]:
    j = load(f"{scene}_still")
    for n in list(j["compare"]["baseline"]["passes"]) + list(j["passes"]):
        if n not in names:
            names.append(n)
print("| scene | configuration | " + " | ".join(names) + " | total |")
print("|---|---|" + "---|" * (len(names) + 1))
for scene in ["default", "helmet"]:
    j = load(f"{scene}_still")
    for label, passes, total in [("reference", j["compare"]["baseline"]["passes"], j["compare"]["baseline"]["total_ms"]),
                                 ("interactive", j["passes"], j["total_ms"])]:
        cells = [f"{passes[n]:.2f}" if n in passes else "" for n in names]
        print(f"| {scene} | {label} | " + " | ".join(cells) + f" | {total:.1f} |")
print("\n(Pass boundaries on lavapipe are approximate: a fragment pass's tail can fall in the next pass's "
      "interval. The totals are exact.)\n")

print("## The parts, one at a time (default scene)\n")
print("| configuration | still ms | still PSNR worst dB | orbit ms | orbit PSNR worst dB | primary steps/px |")
print("|---|---|---|---|---|---|")
fig, ax = plt.subplots(figsize=(6.5, 4))
for i, label in enumerate(parts):
    s, o = load(f"part{i}_still"), load(f"part{i}_orbit")
    print(f"| {label} | {s['total_ms']:.1f} | {psnr(s, 'worst')} | {o['total_ms']:.1f} | {psnr(o, 'worst')} | "
          f"{s['steps_per_pixel']:.1f} |")
    for j, marker in [(s, "o"), (o, "s")]:
        if j.get("psnr_db", {}).get("worst") is not None:
            ax.plot(j["total_ms"], j["psnr_db"]["worst"], marker, color=f"C{i}", label=f"{label} ({j['path']})")
ref = load("default_still")["compare"]["baseline"]["total_ms"]
ax.axvline(ref, color="gray", linestyle=":", label="reference (exact)")
ax.axhline(35, color="gray", linestyle="--", linewidth=0.8)
ax.axhline(30, color="gray", linestyle="--", linewidth=0.8)
ax.set_xlabel("GPU ms per frame (640x360)")
ax.set_ylabel("worst PSNR against the reference, dB")
ax.set_title("default.json: speed against error")
ax.legend(fontsize=6)
fig.tight_layout()
fig.savefig(f"{out}/parts.png", dpi=120)
print("\n![speed against error](interactive/parts.png)\n")

print("## The lighting's tiles\n")
print("`--compare lighting.tiles=false`, interactive, still: with the tiles, a pass first sorts the lighting's "
      "8x8 tiles by what their rays need (shaders/lighting_tiles.comp.glsl) and each is drawn with the variant of "
      "the lighting shader that has that and no more: the meshes' fields where a shadow, AO or reflection ray can "
      "reach an instance's box, the reflection rays' march where a pixel is smooth enough (reflection.max_roughness); "
      "without, one shader with everything draws every pixel (on llvmpipe a branch skips no code). The tests are "
      "conservative: the images are the same (RMSE against the untiled image below).\n")
print("| scene | lighting ms tiled (+ sorting) | untiled | lighting speed-up | total ms tiled | untiled | "
      "tiles: fields and reflections / fields / reflections / neither | RMSE (sRGB) against untiled |")
print("|---|---|---|---|---|---|---|---|")
for scene in ["default", "helmet", "course"]:
    j = load(f"tiles_{scene}")
    b = j["compare"]["baseline"]
    t = j.get("lighting_tiles", {})
    counts = " / ".join(str(t.get(k, 0)) for k in ["fields_and_reflections", "fields", "reflections", "neither"])
    lit, sort = j["passes"]["lighting"], j["passes"].get("lighting_tiles", 0.0)
    print(f"| {scene} | {lit:.1f} (+ {sort:.1f}) | {b['passes']['lighting']:.1f} | "
          f"{b['passes']['lighting'] / (lit + sort):.2f}x | {j['total_ms']:.1f} | {b['total_ms']:.1f} | {counts} | "
          f"{j['compare']['errors']['rmse_srgb']:.4f} |")
print()
print("## The meshes' distance fields (helmet scene)\n")
print("The lighting pass with the meshes' fields against the same pass without them (`--compare "
      "mesh.distance_fields=false`, the two frames interleaved in one process): each shadow and reflection "
      "ray marches each mesh instance inside its box apart from the SDF map, on the tiles whose rays can reach "
      "it (on the helmet scene nearly all: its point light's shadows and the AO around it). In interactive, a "
      "shadow ray reads each instance's light map instead (`mesh.light_map`; the instance's own pixels march "
      "the first step of its field first) and a reflection ray takes at most 24 steps in a field "
      "(`reflection.mesh_steps`); \"marched\" is interactive with both off (`--set mesh.light_map=off --set "
      "reflection.mesh_steps=4096`). The ratio is the median over the frame pairs of with / without (bench's "
      "`ratios`), its quartiles beside it; the milliseconds are each run's medians. PSNR: the still image against the "
      "reference; moving: the worst frame of `--path fly:2` against the reference at each frame's camera.\n")
print("| configuration | lighting ms with fields | without | ratio (quartiles) | total ms with | without | PSNR still dB | moving worst dB |")
print("|---|---|---|---|---|---|---|---|")
moving = {"interactive": load("helmet_fly"), "marched": load("fields_marched_moving")}
still = {"interactive": load("helmet_still"), "marched": load("fields_marched_still")}
for quality in ["reference", "interactive", "marched"]:
    j = load(f"fields_{quality}")
    b = j["compare"]["baseline"]
    s = psnr(still[quality], "worst") if quality in still else "—"
    m = psnr(moving[quality], "worst") if quality in moving else "—"
    q = j["compare"]["ratio_quartiles"]["lighting_ms"]  # (baseline / this: inverted, the order turns)
    ratio = f"{1 / j['compare']['ratios']['lighting_ms']:.2f}x ({1 / q[1]:.2f}-{1 / q[0]:.2f})"
    print(f"| {quality} | {j['passes']['lighting']:.1f} | {b['passes']['lighting']:.1f} | "
          f"{ratio} | {j['total_ms']:.1f} | {b['total_ms']:.1f} | {s} | {m} |")
print()
print("## The course, played (content/game/course.json)\n")
print("`hybrid demo content/game/course.json --headless --script content/game/course_run.json --frames 140 "
      "--fixed-dt 0.05 --size 640x360 --reference 10`: the scripted run that wins the course, the camera following "
      "the marble every frame (the temporal pass reprojects throughout), the spinning pillar and the marble moving; "
      "every 10th frame also drawn in the reference configuration at the same camera and compared.\n")
rows = [json.loads(l) for l in open(f"{out}/course_played.jsonl")]
def median(v):
    v = sorted(v)
    return v[len(v) // 2]
compared = [r for r in rows if "psnr_db" in r]
gpu = median([r["gpu_ms"] for r in rows])
ref = median([r["reference_gpu_ms"] for r in compared])
print("| frames | GPU ms (median) | reference GPU ms (median, compared frames) | speed-up | PSNR worst dB | PSNR mean dB |")
print("|---|---|---|---|---|---|")
print(f"| {len(rows)} | {gpu:.1f} | {ref:.1f} | {ref / gpu:.2f}x | {min(r['psnr_db'] for r in compared):.1f} | "
      f"{sum(r['psnr_db'] for r in compared) / len(compared):.1f} |")
print("\nThe run's own summary (per pass, medians over the frames):\n")
print("```")
print(open(f"{out}/course_played.txt").read().strip())
print("```\n")
print("Data: the JSON of every run in [interactive/](interactive/).")
PY
mv "$here/docs/interactive.md.tmp" "$here/docs/interactive.md"
rm -rf "$out/cache"
echo "make_interactive_docs: wrote docs/interactive.md" >&2
