# A whole run in one file: the paper's four robots on Mars and what `cliffhop plan` should
# plan for them. The plan: section is the planner's request (every key: docs/parameters.md);
# a flag on the command line overrides its key, and the plan file records the request.
#   cliffhop plan --scenario examples/mars-4-run.yaml --out plan.json
#   cliffhop plan --scenario examples/mars-4-run.yaml --terrain cliff.bt   # the same on a cliff
name: mars-4-run
description: The paper's four robots planning 6 m of the flat wall for the least time
plan:
  goal_height_m: 6
  planner: stance-search
  objective: time
  horizon_m: 3
