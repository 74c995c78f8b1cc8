# tests for reports: none yet
