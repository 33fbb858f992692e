$schema: "https://json-schema.org/draft/2020-12/schema"
description: FK spot checks of every arm against an independent numpy DH product.
type: object
additionalProperties: false
default: {}
properties:
  n_random:
    type: integer
    minimum: 1
    maximum: 100000
    default: 200
    description: random joint vectors per arm
  tolerance_m:
    type: number
    exclusiveMinimum: 0
    maximum: 1.0e-3
    default: 1.0e-9
    description: largest allowed difference of any pose entry [m]
