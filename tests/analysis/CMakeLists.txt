# tests for analysis: none yet
