# PT coach: progressive scoring, CPS, adaptive gains (core), the student store (SQLite), and
# the dtr-coach executable.
find_package(SQLite3 REQUIRED)

# Functional core: no clock, no DDS, no allocation after construction.
dtr_add_library(coach_core
  SOURCES src/names.cpp src/coach_config.cpp src/scoring.cpp src/coach.cpp
          src/learner_simulator.cpp
  PUBLIC_DEPS dtr::common)

# Student history (SQLite, WAL).
dtr_add_library(coach_store
  SOURCES src/coach_store.cpp
  PUBLIC_DEPS dtr::coach_core
  PRIVATE_DEPS SQLite::SQLite3)

# The node logic of `dtr-coach run` without DDS (IDL samples in, IDL samples out).
dtr_add_library(coach_node
  SOURCES src/coach_node.cpp src/coach_input_order.cpp src/coach_journal.cpp
  PUBLIC_DEPS dtr::coach_store dtr::common dtr::idl)

# The executable; `run` (the DDS shell) is src/coach_run.cpp, declared in src/coach_run.hpp.
dtr_add_executable(coach
  SOURCES src/main.cpp src/commands.cpp src/coach_run.cpp
  DEPS dtr::coach_node dtr::coach_store dtr::dds CLI11::CLI11)
