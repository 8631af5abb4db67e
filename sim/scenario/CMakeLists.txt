# Module sim_scenario: sources are added by its owner.
