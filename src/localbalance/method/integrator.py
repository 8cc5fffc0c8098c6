"""The per-pixel balanced one-sample MIS mixture at the primary hit (docs/method.md §1–2).

Every camera sample picks one strategy at its primary hit ``x`` with the per-pixel
weights (light, BRDF, and optionally uniform hemisphere), divides by the *mixture*
density, and estimates the incident radiance along the chosen direction by continuing
the path with Mitsuba's usual next-event estimation + BSDF sampling (balance heuristic).
Per pass it returns per-pixel sums (passes.py): RGB, luminance and its square, the
spread within pairs of samples sharing a camera ray, the rays traced by type, and the
sums from which the learners take their steps. Per-pixel coefficients, where given, add
optimal MIS's control variate to each estimate (learning/control.py).
"""

from __future__ import annotations

import drjit as dr
import mitsuba as mi
import numpy as np
from mitsuba.python.ad.integrators.common import ADIntegrator, mis_weight

from ..defaults import MAX_LANES, MAX_WAVEFRONT, PAIR
from ..learning import control
from ..learning.sums import LearningSample, sample_terms
from ..vocabulary import MODES, STRATEGIES, reference_weights
from .passes import accumulate, sample_pixels


class LocalBalanceIntegrator(ADIntegrator):
    r"""
    .. _integrator-localbalance:

    Local balance (:monosp:`localbalance`)
    --------------------------------------

    .. pluginparameters::

     * - max_depth
       - |int|
       - Longest path depth, with Mitsuba's meaning (1: emitters seen directly,
         2: direct lighting, -1: infinite). (Default: 6)
     * - rr_depth
       - |int|
       - Depth from which Russian roulette may end paths. (Default: 5)
     * - strategies
       - |int|
       - 2 (light, BRDF) or 3 (light, BRDF, uniform hemisphere). (Default: 2)
     * - alpha
       - |float|
       - BRDF weight of every pixel for ``render()`` with two strategies; three
         strategies use 1/3 each. Per-pixel weights come from ``set_weights``. (Default: 0.5)
     * - max_wavefront
       - |int|
       - Most samples in one pass (a kernel launch, between two progress reports). (Default: 2^24)
     * - max_lanes
       - |int|
       - Most lanes of one pass, each looping over its share of a pixel's samples: the
         pass's memory, which does not grow with spp. (Default: 2^18)
     * - next_event
       - |bool|
       - Deeper vertices sample the emitters too (next-event estimation, combined with
         BSDF sampling by the balance heuristic); false: BSDF sampling only. (Default: true)

    The control variate's coefficients (per pixel, strategy and RGB channel) come from
    ``set_coefficients`` for ``render()``, or per pass from ``sample_pass``; none: a = 0,
    the paper's estimator.

    Only the primary hit uses the per-pixel weights; deeper vertices use one fixed
    strategy shared by every configuration, so that configurations differ only where
    the paper's method acts.
    """

    def __init__(self, props=mi.Properties()):
        super().__init__(props)
        count = props.get("strategies", 2)
        if count not in STRATEGIES:
            raise ValueError(f"strategies: must be 2 or 3, got {count}")
        self.strategies = STRATEGIES[count]
        self.max_wavefront = props.get("max_wavefront", MAX_WAVEFRONT)
        self.max_lanes = props.get("max_lanes", MAX_LANES)
        self.next_event = props.get("next_event", True)
        alpha = props.get("alpha", 0.5)
        self.default_weights = (1 - alpha, alpha) if count == 2 else reference_weights(3)
        self.weights: np.ndarray | None = None
        self.coefficients: np.ndarray | None = None
        self._emitter_scene: tuple[mi.Scene, mi.Scene] | None = None   # (scene, its emitters' scene)
        self._materials: tuple[mi.Scene, mi.Float] | None = None        # (scene, material_numbers)
        self._channels: dict[frozenset, dict[str, int]] = {}

    # ---------------------------------------------------------------- weights

    def set_weights(self, weights: np.ndarray | None) -> None:
        """Per-pixel weights, shape (H·W, S) in the order of ``self.strategies`` (None: defaults)."""
        self.weights = None if weights is None else np.asarray(weights, dtype=np.float32)

    def pixel_weights(self, n_pixels: int) -> np.ndarray:
        """The weights ``render()`` uses: those set, else the defaults for every pixel."""
        if self.weights is not None:
            if self.weights.shape != (n_pixels, len(self.strategies)):
                raise ValueError(f"weights: shape {self.weights.shape} does not match "
                                 f"({n_pixels}, {len(self.strategies)})")
            return self.weights
        return np.tile(np.asarray(self.default_weights, np.float32), (n_pixels, 1))

    def set_coefficients(self, coefficients: np.ndarray | None) -> None:
        """The control variate's per-pixel coefficients a, shape (H·W, S, 3) in the order
        of ``self.strategies`` (None: none, a = 0)."""
        self.coefficients = None if coefficients is None else np.asarray(coefficients, dtype=np.float32)

    # ----------------------------------------------------------------- render

    def render(self, scene, sensor=0, seed=0, spp=0, develop=True, evaluate=True):
        """Mean RGB image (TensorXf, H×W×3) with the current per-pixel weights."""
        if isinstance(sensor, int):
            sensor = scene.sensors()[sensor]
        film_size = sensor.film().crop_size()
        n_pixels = int(film_size[0] * film_size[1])
        spp = spp or sensor.sampler().sample_count()
        weights = self.pixel_weights(n_pixels)
        shape = (n_pixels, len(self.strategies), control.CHANNELS)
        if self.coefficients is not None and self.coefficients.shape != shape:
            raise ValueError(f"coefficients: shape {self.coefficients.shape} does not match {shape}")
        # independent camera samples: pairs only serve to measure eq. 2's variance
        sums = accumulate(lambda s, n: self.sample_pass(scene, sensor, weights, s, n, group=1,
                                                        coefficients=self.coefficients),
                          spp, n_pixels, self.max_wavefront, seed, phase=0, multiple=1)
        image = (sums["rgb"] / spp).reshape(int(film_size[1]), int(film_size[0]), 3)
        return mi.TensorXf(image.astype(np.float32))

    # ------------------------------------------------------------------- pass

    def sample_pass(self, scene: mi.Scene, sensor: mi.Sensor, weights: np.ndarray,
                    seed: int, spp: int, learning: str = "none", group: int = 2,
                    jitter: bool = True, sums=frozenset(), stride: int = 1,
                    coefficients: np.ndarray | None = None) -> dict[str, np.ndarray]:
        """Render ``spp`` samples per lattice pixel with fixed per-pixel ``weights`` (and the
        control variate's fixed ``coefficients`` (P, S, 3), if given): per-pixel sums.

        See ``passes.sample_pixels`` (``group``, ``jitter``, ``stride``); for ``learning`` =
        direct/global the sums of ``learning.sample_terms`` over that mode's integrand
        are added: the Newton sums, and the further groups of ``sums`` that a learner
        asks for (learning.SUM_GROUPS).
        """
        if learning not in MODES:
            raise ValueError(f"learning: must be one of {', '.join(MODES)}, got {learning!r}")
        groups = frozenset(sums)
        control_terms = learning != "none" and "control" in groups
        weights = [mi.Float(weights[:, i]) for i in range(weights.shape[1])]
        a_by_strategy = None if coefficients is None else \
            [[mi.Float(coefficients[:, k, c]) for c in range(control.CHANNELS)] for k in range(coefficients.shape[1])]

        def estimate(sampler, ray, pixel, hit):
            w = [dr.gather(mi.Float, w_s, pixel) for w_s in weights]
            a = None if a_by_strategy is None else \
                [mi.Color3f(*(dr.gather(mi.Float, a_c, pixel) for a_c in a_s)) for a_s in a_by_strategy]
            L, sample, rays = self._sample_paths(scene, sampler, ray, hit, w, learning, a,
                                                 control=control_terms or a is not None)
            return L, (sample_terms(sample, groups) if learning != "none" else {}), rays

        channels = self.channels(groups) if learning != "none" else {}
        return sample_pixels(scene, sensor, seed, spp, estimate, channels, group, jitter, stride, self.max_lanes)

    def channels(self, groups: frozenset) -> dict[str, int]:
        """The learning terms' names and channel counts for the sum ``groups``: those that
        ``sample_terms`` gives, found once on a one-lane sample."""
        if groups not in self._channels:
            S = len(self.strategies)
            zero, no = mi.Float(0.0), mi.Bool(False)
            sample = LearningSample(F2=zero, Y=zero, r=(zero,) * (S - 1), p_s=(zero,) * S, p=zero, delta=no,
                                    pick=mi.UInt32(0), rays=zero, normal=mi.Vector3f(0.0), material=zero,
                                    depth=zero, lit=no, h=(zero,) * S, F=mi.Color3f(0.0))
            self._channels[groups] = {k: len(v) for k, v in sample_terms(sample, groups).items()}
        return self._channels[groups]

    def _sample_paths(self, scene, sampler, ray, hit, w, learning, a=None, control=False):
        """Per sample: the RGB estimate, what it tells the learners (a LearningSample) and
        the rays it traced by type (beyond the camera ray, whose primary ``hit`` it is given).

        ``a`` (a Color3f per strategy): the control variate's coefficients, subtracted as
        Σ_k a_k (h_k − 1); ``control``: the sample's h is needed (for ``a`` or the moments),
        so every direction a strategy produced gets its densities, whether or not f is zero
        there (the light density traces its ray into the emitters' scene for them too)."""
        ctx = mi.BSDFContext()
        three = len(self.strategies) == 3
        w_L, w_B = w[0], w[1]
        w_U = w[2] if three else mi.Float(0.0)

        # ----------------------- Primary hit x and its emission
        si = hit.compute_surface_interaction(ray, mi.RayFlags.All)
        Le_x = si.emitter(scene).eval(si) if self.max_depth >= 1 else mi.Spectrum(0.0)
        active = si.is_valid() & (self.max_depth >= 2)
        bsdf = si.bsdf(ray)

        # Delta lobes cannot be reached by light or uniform sampling: BSDF sampling only.
        delta = mi.has_flag(bsdf.flags(), mi.BSDFFlags.Delta)
        w_L = dr.select(delta, 0.0, w_L)
        w_U = dr.select(delta, 0.0, w_U)
        w_B = dr.select(delta, 1.0, w_B)

        # ----------------------- Pick one strategy, sample a direction ω
        u = sampler.next_1d()
        u_lobe = sampler.next_1d()
        u2 = sampler.next_2d()
        pick_B = u < w_B
        pick_L = ~pick_B & (u < w_B + w_L)          # else uniform

        bs, bs_weight = bsdf.sample(ctx, si, u_lobe, u2, active & pick_B)
        ds_L, _ = scene.sample_emitter_direction(si, u2, False, active & pick_L)
        ω_U = mi.warp.square_to_uniform_hemisphere(u2)
        ω_U.z = dr.mulsign(ω_U.z, si.wi.z)
        ω_local = dr.select(pick_B, bs.wo, dr.select(pick_L, si.to_local(ds_L.d), ω_U))
        ω = si.to_world(ω_local)

        # ----------------------- Densities: one function per strategy, for every ω
        f, p_B = bsdf.eval_pdf(ctx, si, ω_local, active)     # f includes the cosine
        p_U = dr.select(ω_local.z * si.wi.z > 0, dr.inv_two_pi, 0.0) if three else mi.Float(0.0)

        # A sample its strategy fails to produce contributes zero (a light sample's own check
        # waits for p_L, below), and so does a zero-throughput one (a direction outside the
        # BSDF's lobe): trace nothing for them (a continuation from a back face could be NaN).
        produced = dr.select(pick_B, (bs.pdf > 0) & ((p_B > 0) | delta),
                             dr.select(pick_L, ds_L.pdf > 0, p_U > 0))
        # x is a mixture's and the sample one of its strategies (never uniform with two)
        mixture = active & ~delta
        if not three:
            mixture &= pick_B | pick_L
        produced &= active
        active &= produced & dr.select(delta, dr.any(bs_weight != 0.0), dr.any(f != 0.0))

        # ----------------------- The vertex z along ω, and p_L: the first emitter along ω
        ray_x = si.spawn_ray(ω)
        si_z = scene.ray_intersect(ray_x, active)
        traced_z = mi.Bool(active)   # a copy: `active &=` below changes it in place
        # (a delta lobe has w_L = 0: its p_L is not needed)
        densities = (produced if control else active) & ~delta
        p_L, produced_L, traced_E = self._light_density(scene, si, ω, ds_L, pick_L, densities, si_z, traced_z)
        p = w_B * p_B + w_L * p_L + w_U * p_U
        active &= (~pick_L | produced_L) & ((p > 0) | delta)
        β = dr.select(active, dr.select(delta, bs_weight, f * dr.rcp(p)), 0.0)

        # ----------------------- The control variate's h_k (learning/control.py)
        p_s, w_s = ((p_L, p_B, p_U), (w_L, w_B, w_U)) if three else ((p_L, p_B), (w_L, w_B))
        if control:
            sampled = mixture & produced & (~pick_L | produced_L) & (p > 0)
            picked = (pick_L, pick_B, ~pick_B & ~pick_L)
            h = tuple(dr.select(sampled, p_k * dr.rcp(p), dr.select(mixture & picked[k], dr.rcp(w_k), 0.0))
                      for k, (p_k, w_k) in enumerate(zip(p_s, w_s)))
        else:
            h = (mi.Float(0.0),) * len(p_s)

        # ----------------------- Incident radiance along ω: emission at z, then the path
        Le_z = dr.select(active, si_z.emitter(scene).eval(si_z, active), 0.0)
        L_z, shadow, closest = self._reflected(scene, sampler, si_z, active)
        rays = {"emitter_scene": dr.select(traced_E, 1.0, 0.0), "shadow": shadow,
                "closest_hit": dr.select(traced_z, 1.0, 0.0) + closest}

        F_direct = β * Le_z
        F_global = F_direct + β * L_z
        F_learn = F_direct if learning == "direct" else F_global

        if three:   # d_1, d_2 of docs/method.md §2 (1 = light, 2 = BRDF, 3 = uniform)
            r = ((p_U - p_L) * dr.rcp(p), (p_U - p_B) * dr.rcp(p))
        else:       # r = (p_B − p_L) / p_α
            r = ((p_B - p_L) * dr.rcp(p),)
        r = tuple(dr.select(active & ~delta, ri, 0.0) for ri in r)

        # ----------------------- What the learners read: densities, cost, the hit's features
        Y_learn = mi.luminance(F_learn)
        valid = si.is_valid()
        facing = dr.mulsign(1.0, si.wi.z)   # the normal on the side the camera sees
        sample = LearningSample(
            F2=dr.square(Y_learn), Y=Y_learn, r=r, p_s=p_s, p=p, delta=delta,
            pick=dr.select(pick_B, mi.UInt32(1), dr.select(pick_L, mi.UInt32(0), mi.UInt32(2))),
            rays=1.0 / PAIR + sum(rays.values()),   # the camera ray, shared by a pair, and the rest
            normal=dr.select(valid, si.sh_frame.n * facing, 0.0),
            material=dr.gather(mi.Float, self.material_numbers(scene), dr.reinterpret_array(mi.UInt32, bsdf)),
            depth=dr.select(valid, si.t, 0.0),
            lit=pick_L & active & dr.any(Le_z > 0.0), h=h, F=F_learn)
        L = Le_x + F_global
        if a is not None:
            L -= dr.select(mixture, sum(a_k * (h_k - 1.0) for a_k, h_k in zip(a, h)), 0.0)
        return L, sample, rays

    def _light_density(self, scene, si, ω, ds_L, pick_L, active, si_z, traced_z):
        """p_L(ω) for every ω, blocked or not, whether the light sample ``ds_L`` succeeded,
        and where a ray was traced into the emitters' scene for it.

        The emitter that light sampling would reach along ω is the first one hit in a scene
        of the emitters alone (an occluder does not hide it); an environment emitter also
        answers for every direction. Where the scene's own next hit ``si_z`` is an emitter,
        or nothing, that is the answer and no ray is traced (the emitters' scene holds a
        subset of the shapes). The consistency rule of docs/method.md §1: this one function
        gives p_L for the directions of every strategy, and a light sample succeeds only
        where it gives its own emitter a non-zero density there. ``traced_z``: the lanes
        for which ``si_z`` was traced (the others trace into the emitters' scene). So a back-facing point of a
        one-sided emitter (where the sampler's ``ds.pdf`` is still non-zero), a grazing
        direction that misses the emitter it was aimed at, or an emitter hidden behind
        another is a failed sample, and contributes zero.
        """
        on_emitter = si_z.is_valid() & (dr.reinterpret_array(mi.UInt32, si_z.shape.emitter()) != 0)
        traced = active & ~(traced_z & (~si_z.is_valid() | on_emitter))
        # (p_L needs the emitter point's position and normal alone)
        si_E = self.emitter_scene(scene).ray_intersect(si.spawn_ray(ω), ray_flags=mi.RayFlags.Minimal,
                                                       coherent=False, active=traced)
        # the first area emitter hit, else the environment
        ds = dr.select(on_emitter, mi.DirectionSample3f(scene, si_z, si), mi.DirectionSample3f(scene, si_E, si))
        p_first = scene.pdf_emitter_direction(si, ds, active)
        produced = (ds.emitter == ds_L.emitter) & (p_first > 0)
        p_L = p_first
        env = scene.environment()
        if env is not None:   # the environment also produces directions towards area emitters
            env_ptr = mi.EmitterPtr(env)
            ds_env = dr.zeros(mi.DirectionSample3f, dr.width(ω))
            ds_env.d, ds_env.emitter = ω, env_ptr
            p_L += dr.select(on_emitter | si_E.is_valid(), scene.pdf_emitter_direction(si, ds_env, active), 0.0)
            produced |= ds_L.emitter == env_ptr
        return p_L, produced & pick_L, traced

    def material_numbers(self, scene: mi.Scene) -> mi.Float:
        """Per registry id of a BSDF of ``scene``, its number: 1 + its rank among the scene's
        BSDF ids, sorted (0 where no surface was hit, registry id 0). The pooled learners'
        material guide reads it. A BSDF's registry id itself depends on the order in which
        the scene's objects were loaded, which Mitsuba's parallel loading changes from
        process to process. Built once for the last scene seen, matched by identity."""
        if self._materials is None or self._materials[0] is not scene:
            bsdfs = {int(dr.reinterpret_array(mi.UInt32, mi.BSDFPtr(s.bsdf()))[0]): s.bsdf().id()
                     for s in scene.shapes()}
            rank = {name: i + 1 for i, name in enumerate(sorted(set(bsdfs.values())))}
            numbers = np.zeros(max(bsdfs) + 1, np.float32)
            for registry_id, name in bsdfs.items():
                numbers[registry_id] = rank[name]
            self._materials = (scene, mi.Float(numbers))
        return self._materials[1]

    def emitter_scene(self, scene: mi.Scene) -> mi.Scene:
        """A scene of the shapes of ``scene``'s area emitters alone, built once for the last
        scene seen. The entry keeps its scene and is matched by identity (``is``): an id
        alone is reused by another scene once the first is collected."""
        if self._emitter_scene is None or self._emitter_scene[0] is not scene:
            shapes = {f"emitter_{i}": shape for i, shape in enumerate(scene.shapes())
                      if shape.is_emitter()}
            self._emitter_scene = (scene, mi.load_dict({"type": "scene", **shapes}))
        return self._emitter_scene[1]

    @dr.syntax
    def _reflected(self, scene, sampler, si, active):
        """Radiance leaving ``si`` (the vertex after x) towards x, without its emission,
        and the rays traced for it: shadow rays (next-event visibility) and closest-hit
        rays (BSDF samples).

        Mitsuba's path tracer from vertex 2 on: next-event estimation and BSDF sampling,
        combined by the balance heuristic (BSDF sampling alone without ``next_event``),
        Russian roulette from ``rr_depth``.
        """
        ctx = mi.BSDFContext()
        L = mi.Spectrum(0.0)
        β = mi.Spectrum(1.0)
        shadow, closest = mi.Float(0.0), mi.Float(0.0)
        depth = mi.UInt32(1)
        active = mi.Bool(active)

        while active:
            active_next = (depth + 1 < self.max_depth) & si.is_valid()
            bsdf = si.bsdf()

            # ------------------- Emitter sampling
            active_em = active_next & mi.has_flag(bsdf.flags(), mi.BSDFFlags.Smooth) & self.next_event
            ds, em_weight = scene.sample_emitter_direction(si, sampler.next_2d(), True, active_em)
            shadow += dr.select(active_em, 1.0, 0.0)   # its visibility test, traced for every active lane
            active_em &= ds.pdf != 0.0
            f_em, p_B_em = bsdf.eval_pdf(ctx, si, si.to_local(ds.d), active_em)
            mis_em = dr.select(ds.delta, 1.0, mis_weight(ds.pdf, p_B_em))
            L += dr.select(active_em, β * mis_em * f_em * em_weight, 0.0)

            # ------------------- BSDF sampling, emission at the next vertex
            bs, bs_weight = bsdf.sample(ctx, si, sampler.next_1d(), sampler.next_2d(), active_next)
            # A failed BSDF sample (a back face, a direction outside the lobe) ends the path:
            # nothing is traced for it (the emission along its undefined direction can be NaN).
            active_bs = active_next & (bs.pdf > 0.0) & dr.any(bs_weight != 0.0)
            bs_delta = mi.has_flag(bs.sampled_type, mi.BSDFFlags.Delta)
            si_next = scene.ray_intersect(si.spawn_ray(si.to_world(bs.wo)), active_bs)
            ds = mi.DirectionSample3f(scene, si_next, si)
            p_L_next = scene.pdf_emitter_direction(si, ds, active_bs & ~bs_delta & self.next_event)
            mis_bs = dr.select(bs_delta | (not self.next_event), 1.0, mis_weight(bs.pdf, p_L_next))
            β *= bs_weight
            L += dr.select(active_bs, β * mis_bs * ds.emitter.eval(si_next, active_bs), 0.0)
            closest += dr.select(active_bs, 1.0, 0.0)

            # ------------------- Russian roulette
            si = si_next
            depth += 1
            β_max = dr.max(β)
            rr_active = depth >= self.rr_depth
            rr_prob = dr.minimum(β_max, 0.95)
            rr_continue = sampler.next_1d() < rr_prob
            β[rr_active] *= dr.rcp(rr_prob)
            active = active_bs & (~rr_active | rr_continue) & (β_max != 0.0)
        return L, shadow, closest


mi.register_integrator("localbalance", lambda props: LocalBalanceIntegrator(props))
