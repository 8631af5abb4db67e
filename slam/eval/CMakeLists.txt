# Module slam_eval: sources are added by its owner.
