# Module slam_solve: sources are added by its owner.
