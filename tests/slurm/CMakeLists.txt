# A single-node Slurm cluster (cluster.sh: munged, slurmctld, slurmd on a
# generated config in a temp dir, loopback ports) runs a job array, a
# cancelled job and a failing one.  Skipped (77) without Slurm and munge.
#
#   ctest --test-dir build -R slurm_cluster -V
add_test(NAME slurm_cluster COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster_test.sh)
set_tests_properties(slurm_cluster PROPERTIES
  LABELS "slurm"
  TIMEOUT 300
  SKIP_RETURN_CODE 77)

hug_costs()
