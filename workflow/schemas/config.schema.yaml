$schema: "https://json-schema.org/draft/2020-12/schema"
description: >-
  Configuration of the localbalance pipeline (config/config.yaml). Every object
  rejects unknown keys, so a misspelt key stops the run before any job. Scene names
  come from scene_settings (checked by localbalance.pipeline.plan), not from this file.
type: object
additionalProperties: false
$defs:
  count:
    type: integer
    minimum: 1
  even:
    type: integer
    minimum: 2
    multipleOf: 2
  counts:
    type: array
    items: {$ref: "#/$defs/count"}
    minItems: 1
    uniqueItems: true
  figure:
    type: string
    pattern: "^fig[0-9]{2}$"
  learner:
    description: a learner of `localbalance render --learner` (localbalance.learning.learners.LEARNERS)
    type: string
    enum: [newton, newton-pooled, grid, grid-reuse, grid-reuse-pooled, adam, newton-cv]
  budget:
    type: object
    additionalProperties: false
    required: [resolution, spp, groundtruth_spp, learn_spp, iterations, shown_learn_spp, shown_iterations,
               alpha0, learner_comparison, film_study, timing]
    properties:
      resolution:
        description: film size, a width in pixels (the scene's aspect ratio) or WIDTHxHEIGHT
        oneOf:
          - {$ref: "#/$defs/count"}
          - {type: string, pattern: "^[1-9][0-9]*x[1-9][0-9]*$"}
      stride:
        description: >-
          the lattice of the film that is rendered: in each SxS block of pixels the one at
          (S//2, S//2), so that every output is (resolution/S)^2 (a divisor of the film's
          width and height, checked by localbalance.pipeline.plan)
        type: integer
        minimum: 1
        default: 1
      spp:
        description: total samples per pixel N of every render, learning samples included (even, >= 4)
        $ref: "#/$defs/even"
        minimum: 4
      max_depth:
        description: Mitsuba's max_depth of the global-illumination renders (2 = direct lighting)
        type: integer
        minimum: 3
        default: 6
      groundtruth_spp:
        description: samples per pixel of the ground truth, Mitsuba's path integrator (even, >= 4)
        $ref: "#/$defs/even"
        minimum: 4
      learn_spp:
        description: learning-sample counts M per iteration of the curves figures (even)
        type: array
        items: {$ref: "#/$defs/even"}
        minItems: 1
        uniqueItems: true
      iterations:
        description: iteration counts K of the curves and the convergence figures; one learning run renders them all
        $ref: "#/$defs/counts"
      shown_learn_spp:
        description: M of the figures that show renders (renders, three_strategies, convergence, maps, decomposition), per scene; `default` for the scenes not named
        type: object
        required: [default]
        additionalProperties: {$ref: "#/$defs/even"}
      shown_iterations:
        description: iteration counts K of the columns of the renders and three_strategies figures (the supplemental's 1, 8, 16)
        $ref: "#/$defs/counts"
      alpha0:
        description: >-
          initial BRDF weights of the convergence figure (must include 0.5; each in
          the learning's region, checked by localbalance.pipeline.plan)
        type: array
        items: {type: number}
        minItems: 1
        uniqueItems: true
        contains: {const: 0.5}
        default: [0.1, 0.3, 0.5, 0.7, 0.9]
      learner_comparison:
        description: the sample counts of the learners' figure (every render of it has every seed)
        type: object
        additionalProperties: false
        required: [learn_spp, iterations, ceiling]
        properties:
          render_spp:
            description: >-
              samples per pixel of each K's final render, which measure the weights' V: a
              learner's series (and its reference) then has N = M*K + render_spp at its
              largest K; without it, the budget's spp (the ceiling keeps the budget's)
            $ref: "#/$defs/even"
            minimum: 4
          learn_spp:
            description: learning-sample counts M per iteration of every learner (even)
            type: array
            items: {$ref: "#/$defs/even"}
            minItems: 1
            uniqueItems: true
          iterations: {description: iteration counts K of every learner, $ref: "#/$defs/counts"}
          ceiling:
            description: the converged ceiling, Newton at a large M (learn_spp) after `iterations`
            type: object
            additionalProperties: false
            required: [learn_spp, iterations]
            properties:
              learn_spp: {$ref: "#/$defs/even"}
              iterations: {$ref: "#/$defs/count"}
      film_study:
        description: >-
          the decomposition figure's film study: both learning modes at the shown M and `iterations`, on a
          lattice of `lattice`^2 pixels of each film of `films` (each a multiple of it)
        type: object
        additionalProperties: false
        required: [lattice, films, iterations]
        properties:
          lattice: {description: "the lattice's width in pixels, the same for every film", $ref: "#/$defs/count"}
          films: {description: film widths in pixels, $ref: "#/$defs/counts"}
          spp:
            description: total samples per pixel N of its renders, if not the budget's spp
            $ref: "#/$defs/even"
            minimum: 4
          iterations: {description: the learning iterations K of its renders, $ref: "#/$defs/count"}
          groundtruth_spp:
            description: samples per pixel of the ground truth of each other film, if not the budget's groundtruth_spp
            $ref: "#/$defs/even"
            minimum: 4
          seeds: {description: how many of the render seeds (the first ones) it has, $ref: "#/$defs/count", default: 1}
      timing:
        description: >-
          the timing stage (`localbalance time`): `rounds` interleaved rounds, each timing
          every timed render's learning and `render_spp` samples of its final render; with
          `max_rounds` and `target_se`, more rounds, two at a time, until every ratio's
          standard error is at most `target_se` of it
        type: object
        additionalProperties: false
        required: [rounds]
        dependencies: {max_rounds: [target_se], target_se: [max_rounds]}
        properties:
          rounds: {description: "R, the timed rounds (a standard error needs two)", type: integer, minimum: 2}
          max_rounds: {description: "the most rounds, going on to target_se (at least rounds)", type: integer, minimum: 2}
          target_se:
            description: the relative standard error of every time ratio the rounds go on to
            type: number
            exclusiveMinimum: 0
          render_spp:
            description: render samples per pixel timed per round (default that of localbalance time)
            $ref: "#/$defs/even"
            minimum: 4
      display:
        description: >-
          the lattice the pictures are drawn from (the images and weight maps of the scenes,
          renders, three_strategies, maps and learners figures): each drawn render again on the first render seed, with the
          configuration of its numbers but the stride and N (learning included) given here,
          and ground truths of `groundtruth_spp`; without it, the pictures are the
          measurement's renders of the first seed
        type: object
        additionalProperties: false
        required: [stride, spp, groundtruth_spp]
        properties:
          stride: {description: "the display lattice's stride on the budget's film", $ref: "#/$defs/count"}
          spp: {description: "N of every display render (even, >= 4, at least each drawn render's M*K)", $ref: "#/$defs/even", minimum: 4}
          groundtruth_spp: {description: samples per pixel of the display's ground truths, $ref: "#/$defs/even", minimum: 4}
      seeds:
        description: seeds of the renders and of the ground truth (kept apart so they are independent)
        type: object
        additionalProperties: false
        properties:
          render:
            description: >-
              render seeds; every reference and every render at the shown M has each, and
              epsilon_rel pairs a render with the reference of its seed
            type: array
            items: {type: integer, minimum: 0}
            minItems: 1
            uniqueItems: true
            default: [1]
          render_others:
            description: how many of the render seeds (the first ones) the other M and alpha0 use
            type: integer
            minimum: 1
            default: 1
          groundtruth: {type: integer, minimum: 0, default: 1001}
        default: {}
properties:
  budget:
    description: which entry of `budgets` sets the sample counts
    type: string
    enum: [smoke, default, paper]
    default: default
  scenes:
    description: scenes to render (each a key of scene_settings); figures of scenes left out are skipped
    type: array
    items: {type: string}
    minItems: 1
    uniqueItems: true
  scene_settings:
    description: per scene, its exposure and the strategy count of its learners' figure
    type: object
    additionalProperties:
      type: object
      additionalProperties: false
      properties:
        exposure: {description: tone-mapping exposure in stops, type: number, default: 0.0}
        learner_strategies:
          description: strategy count of the scene's renders in the learners' figure
          type: integer
          enum: [2, 3]
          default: 2
  figures:
    description: >-
      every figure by its name: what it shows and, for a figure of one scene (curves,
      renders, three_strategies, convergence), its scene; a figure of a scene left out of
      `scenes` is skipped, and at most one figure shows each thing (of each scene)
    type: object
    propertyNames: {$ref: "#/$defs/figure"}
    minProperties: 1
    additionalProperties:
      type: object
      additionalProperties: false
      required: [shows]
      properties:
        shows:
          description: >-
            scenes (material maps, direct and global illumination of every scene), curves
            (epsilon_rel per iteration), renders (the reference and learned renders, with their
            weight maps), three_strategies (the same with three strategies), colormap (the
            weights' colour map), convergence (global learning from every alpha0), maps
            (per-pixel efficiency maps), decomposition (the variance decomposition and the film
            study), learners (the learners against Newton and the converged ceiling),
            control_variate (Newton's weights with and without optimal MIS's control variate)
          type: string
          enum: [scenes, curves, colormap, renders, three_strategies, convergence, maps, decomposition, learners,
                 control_variate]
        scene: {description: its scene (a key of scene_settings), type: string}
  learner_comparison:
    description: >-
      the learners' figure (its counts are each budget's learner_comparison); learner
      names are those of `localbalance render --help`, checked by localbalance.pipeline.plan
    type: object
    additionalProperties: false
    required: [learners, objective_learner]
    properties:
      learners:
        description: the learners it compares, newton among them
        type: array
        items: {$ref: "#/$defs/learner"}
        minItems: 1
        uniqueItems: true
        contains: {const: newton}
      objective_learner:
        description: the learner whose two objectives (variance, efficiency) its second panel compares, timed
        $ref: "#/$defs/learner"
  film_study:
    description: the decomposition figure's film study (its counts are each budget's film_study)
    type: object
    additionalProperties: false
    required: [scenes]
    properties:
      scenes:
        description: its scenes (those of `scenes` among them are studied)
        type: array
        items: {type: string}
        uniqueItems: true
  variant:
    description: Mitsuba variant of every render job
    type: string
    enum: [auto, llvm_ad_rgb, cuda_ad_rgb]
    default: auto
  render_threads:
    description: >-
      threads of each render, batch and ground-truth job (Dr.Jit's CPU threads): all (every
      core of --cores) or N, so that --cores C runs C/N of them at once; the timing stage
      always takes every core
    oneOf:
      - {type: integer, minimum: 1}
      - {const: all}
    default: all
  validation:
    type: object
    additionalProperties: false
    properties:
      false_alarm_rate:
        description: two-sided false-alarm rate of one render's z test against the ground truth
        type: number
        exclusiveMinimum: 0
        exclusiveMaximum: 1
        default: 6.3e-5
    default: {}
  budgets:
    description: the sample budgets, selected by `budget`
    type: object
    additionalProperties: false
    required: [smoke, default, paper]
    properties:
      smoke: {$ref: "#/$defs/budget"}
      default: {$ref: "#/$defs/budget"}
      paper: {$ref: "#/$defs/budget"}
required: [budgets, scenes, scene_settings, figures, learner_comparison, film_study]
