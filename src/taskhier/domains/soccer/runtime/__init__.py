"""Running a match across processes: one per robot controller, talking to the simulator."""
