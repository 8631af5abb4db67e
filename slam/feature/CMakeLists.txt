# Module slam_feature: sources are added by its owner.
