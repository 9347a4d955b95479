# integration tests (added below)
