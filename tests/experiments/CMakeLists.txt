# tests for experiments: none yet
