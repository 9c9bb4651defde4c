# A seed, not a find: groups whose entries are not mappings, axes with a map for a list,
# a combination that is a list, an expect that is a sequence.
sweep_version: 1
name: odd
base: nowhere.yaml
groups:
  - 3
  - {name: g, axes: {physics.viscosity.alpha: {a: 1}}, combinations: [[1, 2]], expect: [completed]}
  - {name: h, each_plugin: 7, axes: {"*": ["*"]}}
expect_where: [{where: 1, expect: completed}]
charts: {maps: [{x: a}], error: volume}
metrics: {front: {}, pressure: {data: x.csv}, noise_window: -1}
