"""A light kinematic simulator of RoboCup SPL 2010 soccer: field, ball, Nao bodies, sensing."""
