# Module slam_io: sources are added by its owner.
