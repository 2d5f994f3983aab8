"""Launch scripts, bag play and record, test harness and reports for task-space selection."""
