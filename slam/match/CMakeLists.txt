# Module slam_match: sources are added by its owner.
