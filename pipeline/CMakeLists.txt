# rc-plan (added below)
