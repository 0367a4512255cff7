# cliffhop::analysis: what a climb costs and risks across many of them: Monte Carlo of grip
# failure with its tether load models, the paper's budget, the gait optimiser (NLopt) and the
# trade study. Depends on planner (stance rules, the fixed gait) and below.
cliffhop_add_module(NAME analysis
  SOURCES
    src/montecarlo.cpp
    src/tether_load_model.cpp
    src/budget.cpp
    src/gait_optimizer.cpp
    src/trade_study.cpp
  PUBLIC_DEPS cliffhop::planner
  PRIVATE_DEPS Threads::Threads NLopt::nlopt)
