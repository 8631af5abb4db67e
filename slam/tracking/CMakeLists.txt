# Module slam_tracking: sources are added by its owner.
