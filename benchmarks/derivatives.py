"""The learning sums' ∇V and Hessian against finite differences of the brute-force V, on one scene.

Per replicate: central differences of the image's per-sample variance V along each weight
direction, Richardson-extrapolated from steps h and 2h (and the mixed difference), from
renders with fixed weights that share their random numbers (common random numbers, one
seed per replicate); and the same derivatives from the sums of one learning pass of its
own seed (learning.newton.gradient_hessian; V' = −Σ F² r / M, V'' = 2 Σ F² r² / M for two
strategies). Both are means over the pixels. Rows go to a JSON-lines file as they finish
(a rerun adds replicates); the summary compares the two, mean ± standard error over the
replicates, and their difference in standard errors (the two sides are independent).

Three strategies differentiate in (w_L, w_B), w_U the rest; two in w_B, w_L the rest.
``--brdf-only`` (three strategies) takes the w_B direction alone (dV/dw_B, d²V/dw_B²): six
passes a replicate instead of fourteen.

    python benchmarks/derivatives.py --out results/bench/derivatives.jsonl [--scene S]
        [--weights 0.3,0.3,0.4] [--resolution 32] [--spp 2048] [--h 0.05] [--replicates 36]
"""

from __future__ import annotations

import json
import os

import numpy as np

import common

NAMES = {3: ("dV/dw_L", "dV/dw_B", "d2V/dw_L2", "d2V/dw_L dw_B", "d2V/dw_B2"), 2: ("dV/dw_B", "d2V/dw_B2")}
BRDF_ONLY = (1, 4)   # of NAMES[3]: the w_B direction


def richardson(d_h, d_2h):
    """A central difference with its h² error removed."""
    return (4 * d_h - d_2h) / 3


def finite_differences(V, h: float, S: int, brdf_only: bool = False) -> list[float]:
    """The derivatives of NAMES[S] (or those of BRDF_ONLY) from V(Δ), Δ an offset of the free weights."""
    axes = ((0, 1),) if brdf_only else ((1, 0), (0, 1)) if S == 3 else ((1,),)

    def along(e, k):
        return V(tuple(k * h * x for x in e))

    first = [richardson((along(e, 1) - along(e, -1)) / (2 * h), (along(e, 2) - along(e, -2)) / (4 * h))
             for e in axes]
    second = [richardson((along(e, 1) - 2 * along(e, 0) + along(e, -1)) / h**2,
                         (along(e, 2) - 2 * along(e, 0) + along(e, -2)) / (4 * h**2)) for e in axes]
    if S == 2 or brdf_only:
        return first + second
    mixed = (V((h, h)) - V((h, -h)) - V((-h, h)) + V((-h, -h))) / (4 * h**2)
    return first + [second[0], mixed, second[1]]


def main() -> None:
    ap = common.parser(__doc__.splitlines()[0], resolution=32)
    ap.add_argument("--out", required=True)
    ap.add_argument("--weights", default="0.3,0.3,0.4", help="light,brdf[,uniform] (default %(default)s)")
    ap.add_argument("--spp", type=int, default=2048)
    ap.add_argument("--h", type=float, default=0.05)
    ap.add_argument("--replicates", type=int, default=36)
    ap.add_argument("--brdf-only", action="store_true", help="three strategies: the w_B direction alone")
    args = ap.parse_args()
    w0 = tuple(float(v) for v in args.weights.split(","))
    S = len(w0)
    if args.brdf_only and S != 3:
        ap.error("--brdf-only: with three --weights only")
    names = [NAMES[3][i] for i in BRDF_ONLY] if args.brdf_only else NAMES[S]
    common.start(args)
    from localbalance.learning import newton
    from localbalance.method import run as render

    scene = common.load(args.scene, args.resolution, args)
    integrator = render.make_integrator(render.Configuration(strategies=S, max_depth=args.max_depth))
    sensor = scene.sensors()[0]
    P = int(np.prod(render.film_size(scene)))

    def weights(delta):
        """w0 moved by ``delta`` in the free weights: (w_L, w_B), w_U the rest; or w_B, w_L the rest."""
        w = np.array(w0)
        if S == 3:
            w[:2] += delta
            w[2] = 1 - w[0] - w[1]
        else:
            w[1] += delta[0]
            w[0] = 1 - w[1]
        return np.tile(w.astype(np.float32), (P, 1))

    def image_variance(sums):
        return float(((sums["yy"] - sums["y"] ** 2 / args.spp) / (args.spp - 1)).mean())

    def replicate(r):
        cache = {}

        def V(delta):
            if delta not in cache:
                cache[delta] = image_variance(integrator.sample_pass(scene, sensor, weights(delta), 1000 + r,
                                                                    args.spp, "none"))
            return cache[delta]

        fd = finite_differences(V, args.h, S, args.brdf_only)
        sums = integrator.sample_pass(scene, sensor, weights((0.0,) * (S - 1)), 500000 + r, args.spp, "global")
        if S == 3:
            grad, H = newton.gradient_hessian(sums, args.spp)
            est = [grad[:, 0].mean(), grad[:, 1].mean(), H[:, 0, 0].mean(), H[:, 0, 1].mean(), H[:, 1, 1].mean()]
            est = [est[i] for i in BRDF_ONLY] if args.brdf_only else est
        else:
            est = [(-sums["F2r"] / args.spp).mean(), (2 * sums["F2rr"] / args.spp).mean()]
        return {"replicate": r, "fd": [float(x) for x in fd], "sums": [float(x) for x in est]}

    key = {k: getattr(args, k) for k in ("scene", "resolution", "spp", "h", "weights", "max_depth", "brdf_only")}
    rows = []
    if os.path.exists(args.out):
        with open(args.out) as f:
            rows = [row for row in map(json.loads, f) if row["setting"] == key]
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    for r in range(len(rows), args.replicates):
        row = {"setting": key, **replicate(r)}
        with open(args.out, "a") as f:
            f.write(json.dumps(row) + "\n")
        rows.append(row)
        print(f"replicate {r}: sums {np.round(row['sums'], 4).tolist()} fd {np.round(row['fd'], 4).tolist()}",
              flush=True)
    fd, est = np.array([r["fd"] for r in rows]), np.array([r["sums"] for r in rows])
    (m_fd, se_fd), (m_est, se_est) = common.mean_se(fd), common.mean_se(est)
    print(f"{args.scene} {args.resolution}², {args.spp} spp, max_depth {args.max_depth}, weights {w0}, "
          f"h {args.h}, {len(rows)} replicates: mean ± standard error")
    print(f"{'':<16} {'sums':>18} {'finite differences':>22} {'z':>6}")
    for i, name in enumerate(names):
        z = (m_est[i] - m_fd[i]) / np.hypot(se_est[i], se_fd[i])
        print(f"{name:<16} {m_est[i]:9.4f} ± {se_est[i]:.4f} {m_fd[i]:12.4f} ± {se_fd[i]:.4f} {z:6.2f}")


if __name__ == "__main__":
    main()
