"""Running a match across processes: the simulator as the server, the GameController
broadcasting UDP, and one process per robot controller."""
