# abcirl::closed_loop: a fitted controller run forward on a run's own obstacles from its start
# (the RL controller at an estimate, the LMDP policy at a fitted beta, with the takeover rule
# of docs/model.md 3 when a secondary was fitted), and the behaviour it produces against the
# demonstrator's: goals, first goal, collisions, distance to the observed path.
abcirl_add_library(closed_loop
  SOURCES src/closed_loop.cpp
  PUBLIC abcirl::likelihood abcirl::world)
