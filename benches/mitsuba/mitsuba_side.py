"""Mitsuba 3's side of benches/mitsuba_compare.sh: the scene chapter 5 rendered (its camera,
its two point lights, a ground under the mesh), loaded from the OBJ smoothray exported, then
rendered at 4 samples a pixel with direct lighting, its picture written to the path given
last. Prints one JSON object: the load (OBJ parse
and Embree's build) and the render, in milliseconds, timed in this process."""

import json
import sys
import time

import mitsuba as mi

mi.set_variant("scalar_rgb")
from mitsuba import ScalarTransform4f as T  # noqa: E402

obj, scene_json, width, height, spp, picture = sys.argv[1], sys.argv[2], *map(int, sys.argv[3:6]), sys.argv[6]
s = json.loads(scene_json)
cam = s["camera"]
scene = {
    "type": "scene",
    # A shadow ray a light per camera hit, as smoothray traces: no bounce, no BSDF sample.
    "integrator": {"type": "direct", "emitter_samples": len(s["lights"]), "bsdf_samples": 0},
    "sensor": {
        "type": "perspective",
        "fov": cam["vertical_fov_deg"],
        "fov_axis": "y",
        "to_world": T().look_at(origin=cam["eye"], target=cam["target"], up=[0, 1, 0]),
        "film": {"type": "hdrfilm", "width": width, "height": height, "rfilter": {"type": "box"}},
        "sampler": {"type": "independent", "sample_count": spp},
    },
    "mesh": {"type": "obj", "filename": obj, "bsdf": {"type": "diffuse"}},
    "ground": {
        "type": "rectangle",
        "to_world": T().translate([0, s["ground_height"], 0]) @ T().rotate([1, 0, 0], -90) @ T().scale(1e3),
        "bsdf": {"type": "diffuse"},
    },
}
for k, light in enumerate(s["lights"]):
    # smoothray's lights do not fall off with distance; Mitsuba's do (as they should): scaled by
    # the squared distance to the target, they light it alike. The rays traced are the same.
    d2 = sum((a - b) ** 2 for a, b in zip(light["position"], cam["target"]))
    scene[f"light{k}"] = {
        "type": "point",
        "position": light["position"],
        "intensity": {"type": "rgb", "value": [c * d2 for c in light["intensity"]]},
    }
start = time.perf_counter()
loaded = mi.load_dict(scene)
loaded_at = time.perf_counter()
image = mi.render(loaded, spp=spp)
rendered_at = time.perf_counter()
mi.util.write_bitmap(picture, image)
print(json.dumps({
    "tracer": "mitsuba " + mi.MI_VERSION + " scalar_rgb",
    "load_ms": (loaded_at - start) * 1e3,
    "render_ms": (rendered_at - loaded_at) * 1e3,
    "total_ms": (rendered_at - start) * 1e3,
}))
