# Module slam_system: sources are added by its owner.
