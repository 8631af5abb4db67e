# Module slam_map: sources are added by its owner.
