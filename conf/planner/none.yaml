# Use the scenario's given path (segments or waypoint lists); no planning. The footprint keys
# (from prm.yaml) still serve the re-check of a given path against the scenario's obstacles.
defaults:
  - prm
  - _self_

name: none
