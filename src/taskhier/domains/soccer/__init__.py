"""RoboCup soccer: the SPL GameController protocol and what a team needs around it."""
