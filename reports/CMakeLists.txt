# reports: none yet
