"""The per-pixel balanced one-sample MIS mixture at the primary hit (method.md §1–2).

Every camera sample picks one strategy at its primary hit ``x`` with the per-pixel
weights (light, BRDF, and optionally uniform hemisphere), divides by the *mixture*
density, and estimates the incident radiance along the chosen direction by continuing
the path with Mitsuba's usual next-event estimation + BSDF sampling (balance heuristic).
Per pass it returns per-pixel sums (passes.py): RGB, luminance and its square, the
spread within pairs of samples sharing a camera ray, and the sums from which
learning.py takes Newton steps on the variance.
"""

from __future__ import annotations

import drjit as dr
import mitsuba as mi
import numpy as np
from mitsuba.python.ad.integrators.common import ADIntegrator, mis_weight

from ..defaults import MAX_WAVEFRONT, PAIR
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
       - Most samples in one pass, so that memory does not grow with spp. (Default: 2^21)
     * - next_event
       - |bool|
       - Deeper vertices sample the emitters too (next-event estimation, combined with
         BSDF sampling by the balance heuristic); false: BSDF sampling only. (Default: true)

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
        self.next_event = props.get("next_event", True)
        alpha = props.get("alpha", 0.5)
        self.default_weights = (1 - alpha, alpha) if count == 2 else reference_weights(3)
        self.weights: np.ndarray | None = None
        self._emitter_scenes: dict[int, mi.Scene] = {}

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

    # ----------------------------------------------------------------- render

    def render(self, scene, sensor=0, seed=0, spp=0, develop=True, evaluate=True):
        """Mean RGB image (TensorXf, H×W×3) with the current per-pixel weights."""
        if isinstance(sensor, int):
            sensor = scene.sensors()[sensor]
        film_size = sensor.film().crop_size()
        n_pixels = int(film_size[0] * film_size[1])
        spp = spp or sensor.sampler().sample_count()
        weights = self.pixel_weights(n_pixels)
        # independent camera samples: pairs only serve to measure eq. 2's variance
        sums = accumulate(lambda s, n: self.sample_pass(scene, sensor, weights, s, n, group=1),
                          spp, n_pixels, self.max_wavefront, seed, phase=0, multiple=1)
        image = (sums["rgb"] / spp).reshape(int(film_size[1]), int(film_size[0]), 3)
        return mi.TensorXf(image.astype(np.float32))

    # ------------------------------------------------------------------- pass

    def sample_pass(self, scene: mi.Scene, sensor: mi.Sensor, weights: np.ndarray,
                    seed: int, spp: int, learning: str = "none", group: int = 2,
                    jitter: bool = True, sums=frozenset()) -> dict[str, np.ndarray]:
        """Render ``spp`` samples per pixel with fixed per-pixel ``weights``: per-pixel sums.

        See ``passes.sample_pixels`` (``group``, ``jitter``); for ``learning`` =
        direct/global the sums of ``learning.sample_terms`` over that mode's integrand
        are added: the Newton sums, and the further groups of ``sums`` that a learner
        asks for (learning.SUM_GROUPS).
        """
        if learning not in MODES:
            raise ValueError(f"learning: must be one of {', '.join(MODES)}, got {learning!r}")

        def estimate(sampler, ray, pixel):
            w = [dr.gather(mi.Float, mi.Float(weights[:, i]), pixel) for i in range(weights.shape[1])]
            L, sample = self._sample_paths(scene, sampler, ray, w, learning)
            return L, (sample_terms(sample, sums) if learning != "none" else {})

        return sample_pixels(scene, sensor, seed, spp, estimate, group, jitter)

    def _sample_paths(self, scene, sampler, ray, w, learning):
        """Per sample: the RGB estimate and what it tells the learners (a LearningSample)."""
        ctx = mi.BSDFContext()
        three = len(self.strategies) == 3
        w_L, w_B = w[0], w[1]
        w_U = w[2] if three else mi.Float(0.0)

        # ----------------------- Primary hit x and its emission
        si = scene.ray_intersect(ray, ray_flags=mi.RayFlags.All, coherent=True)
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
        p_L, produced_L = self._light_density(scene, si, ω, ds_L, pick_L, active)
        p_U = dr.select(ω_local.z * si.wi.z > 0, dr.inv_two_pi, 0.0) if three else mi.Float(0.0)
        p = w_B * p_B + w_L * p_L + w_U * p_U

        # A sample its strategy fails to produce contributes zero.
        produced = dr.select(pick_B, (bs.pdf > 0) & ((p_B > 0) | delta),
                             dr.select(pick_L, produced_L, p_U > 0))
        active &= produced & ((p > 0) | delta)
        β = dr.select(delta, bs_weight, f * dr.rcp(p))
        # A zero-throughput sample (a direction outside the BSDF's lobe) contributes zero:
        # trace nothing for it (its continuation from a back face could even be NaN).
        active &= dr.any(β != 0.0)
        β = dr.select(active, β, 0.0)

        # ----------------------- Incident radiance along ω: emission at z, then the path
        ray_x = si.spawn_ray(ω)
        si_z = scene.ray_intersect(ray_x, active)
        Le_z = dr.select(active, si_z.emitter(scene).eval(si_z, active), 0.0)
        L_z, rays_z = self._reflected(scene, sampler, si_z, active)

        F_direct = β * Le_z
        F_global = F_direct + β * L_z
        F_learn = F_direct if learning == "direct" else F_global

        if three:   # d_1, d_2 of method.md §2 (1 = light, 2 = BRDF, 3 = uniform)
            r = ((p_U - p_L) * dr.rcp(p), (p_U - p_B) * dr.rcp(p))
        else:       # r = (p_B − p_L) / p_α
            r = ((p_B - p_L) * dr.rcp(p),)
        r = tuple(dr.select(active & ~delta, ri, 0.0) for ri in r)

        # ----------------------- What the learners read: densities, cost, the hit's features
        Y_learn = mi.luminance(F_learn)
        valid = si.is_valid()
        facing = dr.mulsign(1.0, si.wi.z)   # the normal on the side the camera sees
        sample = LearningSample(
            F2=dr.square(Y_learn), Y=Y_learn, r=r,
            p_s=(p_L, p_B, p_U) if three else (p_L, p_B), p=p, delta=delta,
            pick=dr.select(pick_B, mi.UInt32(1), dr.select(pick_L, mi.UInt32(0), mi.UInt32(2))),
            # camera ray (shared by a pair), the emitter-scene ray of p_L, x → z, then the path
            rays=1.0 / PAIR + dr.select(valid, 1.0, 0.0) + dr.select(active, 1.0, 0.0) + rays_z,
            normal=dr.select(valid, si.sh_frame.n * facing, 0.0),
            material=mi.Float(dr.reinterpret_array(mi.UInt32, bsdf)),   # the BSDF's registry id
            depth=dr.select(valid, si.t, 0.0),
            lit=pick_L & active & dr.any(Le_z > 0.0))
        return Le_x + F_global, sample

    def _light_density(self, scene, si, ω, ds_L, pick_L, active):
        """p_L(ω) for every ω, blocked or not, and whether the light sample ``ds_L`` succeeded.

        The emitter that light sampling would reach along ω is the first one hit in a scene
        of the emitters alone (an occluder does not hide it); an environment emitter also
        answers for every direction. The consistency rule of method.md §1: this one function
        gives p_L for the directions of every strategy, and a light sample succeeds only
        where it gives its own emitter a non-zero density there. So a back-facing point of a
        one-sided emitter (where the sampler's ``ds.pdf`` is still non-zero), a grazing
        direction that misses the emitter it was aimed at, or an emitter hidden behind
        another is a failed sample, and contributes zero.
        """
        si_E = self.emitter_scene(scene).ray_intersect(si.spawn_ray(ω), active)
        ds = mi.DirectionSample3f(scene, si_E, si)    # first area emitter hit, else the environment
        p_first = scene.pdf_emitter_direction(si, ds, active)
        produced = (ds.emitter == ds_L.emitter) & (p_first > 0)
        p_L = p_first
        env = scene.environment()
        if env is not None:   # the environment also produces directions towards area emitters
            env_ptr = mi.EmitterPtr(env)
            ds_env = dr.zeros(mi.DirectionSample3f, dr.width(ω))
            ds_env.d, ds_env.emitter = ω, env_ptr
            p_L += dr.select(si_E.is_valid(), scene.pdf_emitter_direction(si, ds_env, active), 0.0)
            produced |= ds_L.emitter == env_ptr
        return p_L, produced & pick_L

    def emitter_scene(self, scene: mi.Scene) -> mi.Scene:
        """A scene of the shapes of ``scene``'s area emitters alone (built once per scene)."""
        key = id(scene)
        if key not in self._emitter_scenes:
            shapes = {f"emitter_{i}": shape for i, shape in enumerate(scene.shapes())
                      if shape.is_emitter()}
            self._emitter_scenes[key] = mi.load_dict({"type": "scene", **shapes})
        return self._emitter_scenes[key]

    @dr.syntax
    def _reflected(self, scene, sampler, si, active):
        """Radiance leaving ``si`` (the vertex after x) towards x, without its emission,
        and the number of rays traced for it.

        Mitsuba's path tracer from vertex 2 on: next-event estimation and BSDF sampling,
        combined by the balance heuristic (BSDF sampling alone without ``next_event``),
        Russian roulette from ``rr_depth``.
        """
        ctx = mi.BSDFContext()
        L = mi.Spectrum(0.0)
        β = mi.Spectrum(1.0)
        rays = mi.Float(0.0)
        depth = mi.UInt32(1)
        active = mi.Bool(active)

        while active:
            active_next = (depth + 1 < self.max_depth) & si.is_valid()
            bsdf = si.bsdf()

            # ------------------- Emitter sampling
            active_em = active_next & mi.has_flag(bsdf.flags(), mi.BSDFFlags.Smooth) & self.next_event
            ds, em_weight = scene.sample_emitter_direction(si, sampler.next_2d(), True, active_em)
            active_em &= ds.pdf != 0.0
            f_em, p_B_em = bsdf.eval_pdf(ctx, si, si.to_local(ds.d), active_em)
            mis_em = dr.select(ds.delta, 1.0, mis_weight(ds.pdf, p_B_em))
            L += dr.select(active_em, β * mis_em * f_em * em_weight, 0.0)

            # ------------------- BSDF sampling, emission at the next vertex
            bs, bs_weight = bsdf.sample(ctx, si, sampler.next_1d(), sampler.next_2d(), active_next)
            bs_delta = mi.has_flag(bs.sampled_type, mi.BSDFFlags.Delta)
            si_next = scene.ray_intersect(si.spawn_ray(si.to_world(bs.wo)), active_next)
            ds = mi.DirectionSample3f(scene, si_next, si)
            p_L_next = scene.pdf_emitter_direction(si, ds, active_next & ~bs_delta & self.next_event)
            mis_bs = dr.select(bs_delta | (not self.next_event), 1.0, mis_weight(bs.pdf, p_L_next))
            β *= bs_weight
            L += dr.select(active_next, β * mis_bs * ds.emitter.eval(si_next, active_next), 0.0)
            rays += dr.select(active_em, 1.0, 0.0) + dr.select(active_next, 1.0, 0.0)

            # ------------------- Russian roulette
            si = si_next
            depth += 1
            β_max = dr.max(β)
            rr_active = depth >= self.rr_depth
            rr_prob = dr.minimum(β_max, 0.95)
            rr_continue = sampler.next_1d() < rr_prob
            β[rr_active] *= dr.rcp(rr_prob)
            active = active_next & (~rr_active | rr_continue) & (β_max != 0.0)
        return L, rays


mi.register_integrator("localbalance", lambda props: LocalBalanceIntegrator(props))
