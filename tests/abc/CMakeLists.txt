# tests for abc: none yet
