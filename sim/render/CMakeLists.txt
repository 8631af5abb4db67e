# Module sim_render: sources are added by its owner.
