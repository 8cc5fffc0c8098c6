# The grammar of claims.yaml (JSON Schema, draft 2020-12), checked by
# localbalance.claims.spec.load. A branch that a rule or a combination of keys selects has
# a `description`: the one-line error names the claim and says that description.
$schema: "https://json-schema.org/draft/2020-12/schema"
title: The supplemental's claims and how each is read and decided
type: object
required: [decision, printed, studies, claims]
additionalProperties: false
properties:
  decision:
    description: the tolerances of the verdicts (claims.yaml says what each means)
    type: object
    required: [false_alarm_rate, size_factor, alpha, rounding, reach]
    additionalProperties: false
    properties:
      false_alarm_rate: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
      size_factor: {type: number, minimum: 1}
      alpha: {type: number, exclusiveMinimum: 0}
      rounding: {type: number, minimum: 0}
      reach: {type: number, exclusiveMinimum: 0}
  printed:
    description: >-
      the numbers printed under the images of Figs. 6–10, by the kind of table that has
      them (renders, three_strategies), then scene: the reference's V and T, and per
      learning and K a column's ε_rel (%), V and T (s)
    type: object
    required: [renders, three_strategies]
    additionalProperties: false
    properties:
      renders: {$ref: "#/$defs/printed_figures"}
      three_strategies: {$ref: "#/$defs/printed_figures"}
  studies:
    description: committed runs whose tables the claims of their scenes (per sample) are also decided on
    type: object
    additionalProperties: {$ref: "#/$defs/study"}
  claims:
    type: array
    items: {$ref: "#/$defs/claim"}

$defs:
  table:
    description: >-
      curves, renders, three_strategies: the scene's figure of that kind in
      config/config.yaml; learners, decomposition: the one figure of that kind; quantities:
      the claims' own table of what no figure table has
    enum: [curves, renders, three_strategies, learners, control_variate, decomposition, quantities]

  placeholder:
    description: a {placeholder} that the claim's `each` fills in
    type: string
    pattern: "^\\{\\w+\\}$"

  printed_figures:
    type: object
    additionalProperties:
      type: object
      required: [reference]
      properties:
        reference:
          type: object
          required: [V, T]
          additionalProperties: false
          properties: {V: {type: number}, T: {type: number}}
      additionalProperties:
        description: per K, a column's printed numbers
        type: object
        additionalProperties:
          type: object
          required: [epsilon_rel, V, T]
          additionalProperties: false
          properties: {epsilon_rel: {type: number}, V: {type: number}, T: {type: number}}

  study:
    type: object
    required: [what, folder, scenes, tables, names, shown_learn_spp, seeds]
    additionalProperties: false
    properties:
      what: {description: "the study's change, as the notes say it", type: string}
      folder: {description: its tables and record, in the package, type: string}
      scenes: {type: array, items: {type: string}, minItems: 1}
      tables: {description: the kinds of table it has, type: array, items: {$ref: "#/$defs/table"}}
      names: {description: "the renders it has (null: every one)", type: [array, "null"], items: {type: string}}
      shown_learn_spp: {description: "the M of its unnamed learned renders (null: the budget's)", type: [integer, "null"]}
      seeds: {type: integer, minimum: 1}

  quantity:
    description: >-
      what is read: `key` (a column; `<key>_se` its standard error) of the rows of
      `table` of `scene` ("*": every configured scene that has the table, less `exclude`)
      that match `render`; `best` takes the best of the matching rows of the
      supplemental's method (any M), chosen on the first seed and reported on the others
    type: object
    required: [table, scene, render, key]
    additionalProperties: false
    properties:
      table: {$ref: "#/$defs/table"}
      scene: {type: string}
      exclude: {type: array, items: {type: string}}
      key: {type: string}
      best: {enum: [max, min]}
      render: {$ref: "#/$defs/render"}

  render:
    description: >-
      the render a quantity reads; by default the supplemental's method (Newton on V from
      α₀ = 0.5) at the scene's shown M
    type: object
    additionalProperties: false
    properties:
      learning:
        anyOf:
          - enum: [none, direct, global]
          - $ref: "#/$defs/placeholder"
      K:
        description: the supplemental's iteration count (the budget's largest K below it where it lacks it)
        anyOf: [{type: integer}, {$ref: "#/$defs/placeholder"}]
      M:
        description: a number, or smallest | largest of the rows
        anyOf: [{type: integer}, {enum: [smallest, largest]}]
      name: {description: a render of that name, type: string}
      strategies:
        description: 2 or 3, or a list of them
        anyOf:
          - enum: [2, 3]
          - {type: array, items: {enum: [2, 3]}, minItems: 1}
      learner: {type: string}
      objective: {type: string}
      film: {description: the film study's smallest | largest film, enum: [smallest, largest]}
      ceiling:
        description: >-
          the learners' figure's converged ceiling (with `learner`: its counts with that
          learner); without it, a quantity never reads a ceiling's row
        type: boolean

  claim:
    type: object
    required: [claim, group, source, quantity, rule]
    additionalProperties: false
    properties:
      claim: {description: "its words, with {placeholders} filled in from `each`", type: string}
      group: {description: the heading it is summed up under (docs/summary.md), type: string}
      source: {description: "where the supplemental makes it (or, for the artifact's own, where we do)", type: string}
      each:
        description: >-
          the claim once per value of each placeholder (scene: "*" = every configured scene
          that has the tables, "convergence" = the convergence figure's scene, or named
          scenes, those configured). A size claim applies only to the supplemental's scenes
          with a value.
        type: object
        additionalProperties:
          anyOf: [{type: array, minItems: 1}, {enum: ["*", convergence]}]
      quantity: {$ref: "#/$defs/quantity"}
      rule:
        description: >-
          size (≈ the supplemental's value), near (within `alpha` of `value`), above / below
          (`than`: a number, or a quantity, then the difference is decided), reaches (the
          ratio to the quantity `than` above `reach`), at_least (`value`, for a quantity
          without noise)
        enum: [size, near, above, below, at_least, reaches]
      than:
        if: {type: object}
        then: {$ref: "#/$defs/quantity"}
        else: {description: a number or a quantity, type: number}
      value: {type: number}
      supplemental:
        description: "the supplemental's value where `printed` does not give it (per scene: a mapping)"
        anyOf: [{type: number}, {type: object, additionalProperties: {type: number}}]
      not_comparable: {description: "why the row's value cannot be compared (shown, not counted)", type: string}
      by_construction: {description: why the row holds by construction (shown, not counted), type: string}
      premise: {description: "the row (its words) the claim rests on: its failure is the claim's cause", type: string}
      versions:
        description: >-
          of an ε_rel claim (key epsilon_rel), the rows it makes: some of per sample
          (ε_rel_per_sample, 1/(V·N)), timed (ε_rel, 1/(V·T)) and by rays (ε_rel_rays, rays
          as the cost); all three by default
        type: array
        minItems: 1
        uniqueItems: true
        items: {enum: [per sample, timed, by rays]}
      stated_for:
        description: >-
          the scenes the supplemental states the claim for; its instances on other scenes
          are the artifact's own (their group), the source saying so
        type: array
        minItems: 1
        items: {type: string}
      figure:
        description: the figure the report links the row to, when it is not the table's
        enum: [renders, scenes, convergence, colormap]
    allOf:
      - if: {required: [rule], properties: {rule: {const: size}}}
        then:
          description: rule size takes neither than nor value
          not: {anyOf: [{required: [than]}, {required: [value]}]}
      - if: {required: [rule], properties: {rule: {enum: [near, at_least]}}}
        then:
          description: rules near and at_least take a value, and no than
          required: [value]
          not: {required: [than]}
      - if: {required: [rule], properties: {rule: {enum: [above, below]}}}
        then:
          description: rules above and below take a than (a number or a quantity), and no value
          required: [than]
          not: {required: [value]}
      - if: {required: [rule], properties: {rule: {const: reaches}}}
        then:
          description: rule reaches takes a quantity as than, and no value
          required: [than]
          properties: {than: {type: object}}
          not: {required: [value]}
      - description: a claim is either not_comparable or by_construction, not both
        not: {required: [not_comparable, by_construction]}
      - if: {required: [versions]}
        then:
          description: only a claim on epsilon_rel has versions
          properties: {quantity: {properties: {key: {const: epsilon_rel}}}}
