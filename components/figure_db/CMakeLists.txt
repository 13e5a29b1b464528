# Waltz figure database: the six figures of the paper (forward, backward, CCLF, CCLB, CCRF,
# CCRB) generated from step geometry with minimum-jerk profiles (no motion-capture data
# exists), stored as CSV data in config/figures/, loaded by the admittance controller's
# motion generator (eq. 4). `dtr-figure-db generate` writes the data; `check` verifies it.
dtr_add_library(figure_db
  SOURCES src/figure_names.cpp src/min_jerk.cpp src/figure_profile.cpp
          src/figure_database.cpp src/figure_geometry.cpp src/figure_generator.cpp
          src/profile_limits.cpp
  PUBLIC_DEPS dtr::common Eigen3::Eigen)

dtr_add_executable(figure-db
  SOURCES src/main.cpp
  DEPS dtr::figure_db dtr::dds CLI11::CLI11)

# Xd'(u) is evaluated at every step of the controller (and of the fast experiment runner,
# issue 19): -O3, no fast-math (the same results).
set_source_files_properties(src/figure_profile.cpp PROPERTIES COMPILE_OPTIONS "$<$<NOT:$<CONFIG:Debug>>:-O3>")
