# Module slam_optimize: sources are added by its owner.
