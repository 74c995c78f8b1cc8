# tests for likelihood: none yet
