# Module slam_mapping: sources are added by its owner.
