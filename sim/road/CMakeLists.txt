# Module sim_road: sources are added by its owner.
