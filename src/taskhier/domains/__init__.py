"""Ready-made domains: environments and hierarchies to run, learn and compare."""
