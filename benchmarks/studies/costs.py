"""Where a sample's time goes: the cost of each kind of ray, and the rest (issue 13, the clock).

Question: in the indirect Cornell box the efficiency objective (grid-reuse-pooled) cut the
rays per sample by about 32 % while the time per sample fell about 8 % (the premise as
the script's first commit, ece9968, states it): what does a sample's time consist of,
and do the rays saved predict the time saved?

Answer: no recorded answer. No commit message or committed doc quotes a run of this
script (it was drafted in ece9968, "timing (not yet run)", and extended in f5def3e,
e0ca5d3 and d642e23 without a result).

    .venv/bin/python benchmarks/studies/costs.py [--resolution 64] [--learn-spp 128] [--iterations 8]
        [--spp 3072] [--rounds 5] [--repeats 7]

It measures, on the scene's own distributions of rays:

1. the cost of each kind of ray, by kernels that trace only that kind over rays stored
   beforehand, less a kernel that reads the same rays and traces none: camera rays
   (coherent), emitter-scene rays (p_L of every direction: the ray from the primary hit x
   against ``integrator.emitter_scene``), shadow rays (``ray_test`` from the next vertex z
   to a light sample) and closest-hit rays (x → z, and z's BSDF-sampled ray), each with
   the surface interaction the integrator asks for. The rays come from the primary hits
   and the next vertices of α = 0.5 samples. Each kind also with a random half and tenth
   of its lanes masked off: in a vectorised kernel a masked lane may cost like an active one;
2. the time per sample of whole runs (learning and render, ``method.timing.clock``: one
   process, interleaved rounds) of the reference and of the learner under each objective,
   with their rays per sample by type (stats ``rays_per_sample_by_type``);
3. the model t = c₀ + Σ_type n_type·c_type: the fixed cost per sample c₀ (everything that
   is not a ray: sampling, BSDF evaluation, the sums) of each run, and each objective's
   time per sample predicted with the reference's c₀, against the measured one; and with
   c₀ split into a cost per sample and one per path vertex (from the reference and the
   variance objective), the efficiency objective's predicted.
"""

from __future__ import annotations

import json
import os
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))   # benchmarks/, for common
import common  # noqa: E402

from localbalance.host import machine  # noqa: E402

KINDS = ("camera", "emitter_scene", "shadow", "closest_hit")
FRACTIONS = (1.0, 0.5, 0.1)   # the lanes active in a kernel


def ray_sets(scene, spp: int, seed: int, stride: int) -> dict:
    """kind -> rays of that kind (evaluated), from α = 0.5 samples of every pixel of the
    lattice; the closest-hit set holds the x → z rays and z's BSDF rays, also apart."""
    import drjit as dr
    import mitsuba as mi

    sensor = scene.sensors()[0]
    W, H = (int(v) for v in sensor.film().crop_size())
    w = W // stride
    n = w * (H // stride) * spp
    index = dr.arange(mi.UInt32, n)
    pixel = index // spp
    rng = mi.PCG32(n, mi.UInt64(index) + (seed << 32))
    film = (mi.Vector2f(mi.Float(pixel % w), mi.Float(pixel // w)) * stride + stride // 2
            + mi.Vector2f(rng.next_float32(), rng.next_float32()))
    ray, _ = sensor.sample_ray(time=0.0, sample1=0.0, sample2=film / mi.ScalarVector2f(W, H),
                               sample3=mi.Point2f(rng.next_float32(), rng.next_float32()))
    sampler = sensor.sampler().clone()
    sampler.seed(seed, n)
    ctx = mi.BSDFContext()
    si = scene.ray_intersect(ray, ray_flags=mi.RayFlags.All, coherent=True)
    valid = si.is_valid()
    pick_B = sampler.next_1d() < 0.5
    bs, _ = si.bsdf(ray).sample(ctx, si, sampler.next_1d(), sampler.next_2d(), valid & pick_B)
    ds, _ = scene.sample_emitter_direction(si, sampler.next_2d(), False, valid & ~pick_B)
    ray_x = si.spawn_ray(dr.select(pick_B, si.to_world(bs.wo), ds.d))
    si_z = scene.ray_intersect(ray_x, valid)
    valid_z = valid & si_z.is_valid()
    ds_z, _ = scene.sample_emitter_direction(si_z, sampler.next_2d(), False, valid_z)
    shadow = si_z.spawn_ray_to(ds_z.p)
    bs_z, _ = si_z.bsdf().sample(ctx, si_z, sampler.next_1d(), sampler.next_2d(), valid_z)
    ray_z = si_z.spawn_ray(si_z.to_world(bs_z.wo))

    def rays(o, d, maxt):
        r = mi.Ray3f(o, d)
        r.maxt = maxt
        return r

    def kept(r, mask):
        index = dr.compress(mask)
        return rays(dr.gather(mi.Point3f, r.o, index), dr.gather(mi.Vector3f, r.d, index),
                    dr.gather(mi.Float, r.maxt, index))

    first, deeper = kept(ray_x, valid), kept(ray_z, valid_z & (bs_z.pdf > 0))
    sets = {"camera": mi.Ray3f(ray), "emitter_scene": first,
            "shadow": kept(shadow, valid_z & (ds_z.pdf > 0)),
            "closest_hit": rays(mi.Point3f(*(dr.concat([first.o[i], deeper.o[i]]) for i in range(3))),
                                mi.Vector3f(*(dr.concat([first.d[i], deeper.d[i]]) for i in range(3))),
                                dr.concat([first.maxt, deeper.maxt])),
            "closest_hit x->z": first, "closest_hit z->": deeper}
    for r in sets.values():
        dr.eval(r.o, r.d, r.maxt)
    return sets


def trace(kind: str, scene, emitters, rays, active):
    """The values a kernel tracing ``rays`` of ``kind`` writes (None: trace nothing)."""
    import drjit as dr
    import mitsuba as mi

    if kind == "read":
        return dr.select(active, rays.o.x + rays.d.y + rays.maxt, 0.0)
    if kind == "shadow":
        return scene.ray_test(rays, active)
    target = emitters if kind == "emitter_scene" else scene   # closest_hit*: the scene
    si = target.ray_intersect(rays, ray_flags=mi.RayFlags.All, coherent=kind == "camera", active=active)
    return si.t + si.p.x + si.sh_frame.n.y + si.uv.x + mi.Float(dr.reinterpret_array(mi.UInt32, si.shape))


def ray_costs(scene, integrator, spp: int, seed: int, stride: int, repeats: int) -> dict:
    """Per kind and fraction of active lanes: seconds per lane and per active ray, less
    the reading kernel's (median of interleaved repeats)."""
    import drjit as dr
    import mitsuba as mi

    sets = ray_sets(scene, spp, seed, stride)
    emitters = integrator.emitter_scene(scene)
    cases = []
    for kind, rays in sets.items():
        n = dr.width(rays.o)
        u = mi.PCG32(n, dr.arange(mi.UInt64, n)).next_float32()
        for f in FRACTIONS:
            active = u < f
            dr.eval(active)
            cases += [(kind, f, rays, active), ("read", f, rays, active)]

    def once(case):
        kind, _, rays, active = case
        t0 = time.perf_counter()
        dr.eval(trace(kind, scene, emitters, rays, active))
        dr.sync_thread()
        return time.perf_counter() - t0

    for case in cases:
        once(case)                              # compile
    seconds = {i: [] for i in range(len(cases))}
    for r in range(repeats):
        for i in (range(len(cases)) if r % 2 else reversed(range(len(cases)))):
            seconds[i].append(once(cases[i]))
    out = {}
    for i in range(0, len(cases), 2):
        kind, f, rays, _ = cases[i]
        n = dr.width(rays.o)
        extra = [a - b for a, b in zip(seconds[i], seconds[i + 1])]
        out.setdefault(kind, {})[f] = {"rays": n, "per_lane_ns": 1e9 * statistics.median(extra) / n,
                                       "per_active_ray_ns": 1e9 * statistics.median(extra) / (f * n),
                                       "read_ns_per_lane": 1e9 * statistics.median(seconds[i + 1]) / n}
    return out


def main():
    p = common.parser(__doc__.splitlines()[0], scene=common.scene_path("cornell-indirect"), resolution=64)
    p.add_argument("--stride", type=int, help="render the lattice of every S-th film pixel")
    p.add_argument("--learner", default="grid-reuse-pooled")
    p.add_argument("--learn-spp", type=int, default=128)
    p.add_argument("--iterations", type=int, default=8)
    p.add_argument("--spp", type=int, default=3072)
    p.add_argument("--ray-spp", type=int, default=256, help="samples per pixel of the ray sets")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--rounds", type=int, default=5)
    p.add_argument("--repeats", type=int, default=7)
    args = p.parse_args()
    variant = common.start(args)
    from localbalance.method import timing
    from localbalance.method.run import Configuration, make_integrator, run
    from localbalance.vocabulary import OBJECTIVES

    scene = common.load(args.scene, args.resolution, args)
    import drjit as dr

    load = os.getloadavg()
    shared = {"max_depth": args.max_depth, **({"stride": args.stride} if args.stride else {})}   # every run's
    configs = {"reference": Configuration(spp=args.spp, seed=args.seed, **shared)}
    for objective in OBJECTIVES:
        configs[objective] = Configuration(learning="global", iterations=args.iterations, learn_spp=args.learn_spp,
                                           spp=args.spp, seed=args.seed, learner=args.learner, objective=objective,
                                           **shared)
    rays = {}
    for name, config in configs.items():
        stats = run(scene, config, progress=False).stats
        if "rays_per_sample_by_type" not in stats:
            raise SystemExit("stats.json has no rays_per_sample_by_type (the integrator's ray counts)")
        rays[name] = stats["rays_per_sample_by_type"]
    plan = [timing.TimedRun(config, {config.iterations: (name,)}) for name, config in configs.items()]
    seconds, _ = timing.clock(scene, [(series, None) for series in plan], args.rounds)
    P = (args.resolution // (args.stride or 1)) ** 2
    per_sample = {name: [c.seconds(0.0) / (args.spp * P) for c in seconds[i][config.iterations]]
                  for i, (name, config) in enumerate(configs.items())}
    costs = ray_costs(scene, make_integrator(configs["reference"]), args.ray_spp, args.seed, args.stride or 1,
                      args.repeats)

    c = {kind: costs[kind][1.0]["per_active_ray_ns"] for kind in KINDS}
    t = {name: 1e9 * statistics.median(v) for name, v in per_sample.items()}
    rays_cost = {name: sum(rays[name][kind] * c[kind] for kind in KINDS) for name in configs}
    c0 = {name: t[name] - rays_cost[name] for name in configs}
    predicted = {name: c0["reference"] + rays_cost[name] for name in configs}
    # the fixed cost as a cost per sample and one per path vertex (a closest hit: its BSDF
    # sampling and evaluation, emitter sampling, MIS), from the reference and the variance
    # objective; the efficiency objective's time predicted from it
    hits = {name: rays[name]["closest_hit"] for name in configs}
    per_vertex = (c0["variance"] - c0["reference"]) / (hits["variance"] - hits["reference"])
    per_sample_fixed = c0["reference"] - per_vertex * hits["reference"]
    predicted_vertices = {name: per_sample_fixed + per_vertex * hits[name] + rays_cost[name] for name in configs}
    paired = timing.median_and_error([a / b for a, b in zip(per_sample["efficiency"], per_sample["variance"])])
    report = {
        "scene": os.path.relpath(args.scene, common.ROOT), "resolution": args.resolution,
        "learner": args.learner, "learn_spp": args.learn_spp, "iterations": args.iterations, "spp": args.spp,
        "rounds": args.rounds, "repeats": args.repeats, "variant": variant, "threads": dr.thread_count(),
        "machine": machine(), "load_average_before": list(load), "load_average_after": list(os.getloadavg()),
        "ray_costs": costs, "rays_per_sample_by_type": rays,
        "rays_per_sample": {name: sum(v.values()) for name, v in rays.items()},
        "time_per_sample_ns": t, "time_per_sample_rounds_ns": {k: [1e9 * x for x in v] for k, v in per_sample.items()},
        "ray_time_per_sample_ns": rays_cost, "fixed_cost_per_sample_ns": c0,
        "predicted_time_per_sample_ns": predicted,
        "fixed_cost_model_ns": {"per_sample": per_sample_fixed, "per_vertex": per_vertex},
        "predicted_with_vertices_ns": predicted_vertices,
        "efficiency_over_variance": {
            "rays": sum(rays["efficiency"].values()) / sum(rays["variance"].values()),
            "time_measured": paired[0], "time_measured_se": paired[1],
            "time_predicted": predicted["efficiency"] / predicted["variance"],
            "time_predicted_with_vertices": predicted_vertices["efficiency"] / predicted_vertices["variance"]},
    }
    print(f"{report['scene']} {args.resolution}², {dr.thread_count()} threads, load {load[0]:.1f} -> "
          f"{os.getloadavg()[0]:.1f}", file=sys.stderr)
    for kind in costs:
        print(f"  {kind:<18} " + ", ".join(f"{f:g} active: {v['per_active_ray_ns']:.1f} ns/ray"
                                           for f, v in costs[kind].items()), file=sys.stderr)
    for name in configs:
        print(f"  {name:<10} {sum(rays[name].values()):.3f} rays/sample, {t[name]:.1f} ns/sample measured, "
              f"{predicted[name]:.1f} predicted; fixed {c0[name]:.1f} ns", file=sys.stderr)
    print(f"  efficiency / variance: rays {report['efficiency_over_variance']['rays']:.3f}, time "
          f"{paired[0]:.3f} ± {paired[1]:.3f} measured, {report['efficiency_over_variance']['time_predicted']:.3f}"
          f" predicted by rays and a fixed cost per sample, "
          f"{report['efficiency_over_variance']['time_predicted_with_vertices']:.3f} with one per vertex too",
          file=sys.stderr)
    json.dump(report, sys.stdout, indent=2)
    print()


if __name__ == "__main__":
    main()
