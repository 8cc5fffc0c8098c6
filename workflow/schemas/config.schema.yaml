$schema: "https://json-schema.org/draft/2020-12/schema"
description: >-
  Configuration of the localbalance pipeline (config/config.yaml). Every object
  rejects unknown keys, so a misspelt key stops the run before any job.
type: object
additionalProperties: false
$defs:
  scene:
    type: string
    enum: [cornell-box, statue, cornell-indirect, bathroom]
  count:
    type: integer
    minimum: 1
  counts:
    type: array
    items: {$ref: "#/$defs/count"}
    minItems: 1
    uniqueItems: true
  profile:
    type: object
    additionalProperties: false
    required: [resolution, spp, groundtruth_spp, learn_spp, iterations, shown_learn_spp, shown_iterations]
    properties:
      resolution:
        description: image size, a width in pixels (the scene's aspect ratio) or WIDTHxHEIGHT
        oneOf:
          - {$ref: "#/$defs/count"}
          - {type: string, pattern: "^[1-9][0-9]*x[1-9][0-9]*$"}
      spp:
        description: total samples per pixel N of every render, learning samples included
        $ref: "#/$defs/count"
      max_depth:
        description: Mitsuba's max_depth of the global-illumination renders (2 = direct lighting)
        type: integer
        minimum: 3
        default: 8
      groundtruth_spp:
        description: samples per pixel of the ground truth (Mitsuba's path integrator)
        $ref: "#/$defs/count"
      learn_spp:
        description: learning-sample counts M per iteration plotted in Figs. 2-4
        $ref: "#/$defs/counts"
      iterations:
        description: iteration counts K rendered for Figs. 2-4 and 11 (one render each)
        $ref: "#/$defs/counts"
      shown_learn_spp:
        description: M of Figs. 6-12, per scene; `default` for the scenes not named
        type: object
        additionalProperties: false
        required: [default]
        properties:
          default: {$ref: "#/$defs/count"}
          cornell-box: {$ref: "#/$defs/count"}
          statue: {$ref: "#/$defs/count"}
          cornell-indirect: {$ref: "#/$defs/count"}
          bathroom: {$ref: "#/$defs/count"}
      shown_iterations:
        description: iteration counts K of the columns of Figs. 6-10 (the supplemental's 1, 8, 16)
        $ref: "#/$defs/counts"
      alpha0:
        description: initial BRDF weights of Fig. 11's convergence study (must include 0.5)
        type: array
        items: {type: number, minimum: 0.1, maximum: 0.9}
        minItems: 1
        uniqueItems: true
        contains: {const: 0.5}
        default: [0.1, 0.3, 0.5, 0.7, 0.9]
      seeds:
        description: base seeds of the renders and of the ground truth (kept apart so they are independent)
        type: object
        additionalProperties: false
        properties:
          render: {type: integer, minimum: 0, default: 1}
          groundtruth: {type: integer, minimum: 0, default: 1001}
        default: {}
properties:
  profile:
    description: which entry of `profiles` sets the sample counts
    type: string
    enum: [smoke, default, paper]
    default: default
  scenes:
    description: scenes to render; figures of scenes left out are skipped
    type: array
    items: {$ref: "#/$defs/scene"}
    minItems: 1
    uniqueItems: true
    default: [cornell-box, statue, cornell-indirect, bathroom]
  variant:
    description: Mitsuba variant of every render job
    type: string
    enum: [auto, llvm_ad_rgb, cuda_ad_rgb]
    default: auto
  exposure:
    description: tone-mapping exposure of each scene, in stops
    type: object
    additionalProperties: false
    properties:
      cornell-box: {type: number, default: 0.0}
      statue: {type: number, default: 0.0}
      cornell-indirect: {type: number, default: 0.0}
      bathroom: {type: number, default: 0.0}
    default: {}
  convergence_scene:
    description: scene of Fig. 11
    $ref: "#/$defs/scene"
    default: cornell-box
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
  profiles:
    description: the sample-count profiles, selected by `profile`
    type: object
    additionalProperties: false
    required: [smoke, default, paper]
    properties:
      smoke: {$ref: "#/$defs/profile"}
      default: {$ref: "#/$defs/profile"}
      paper: {$ref: "#/$defs/profile"}
required: [profiles]
