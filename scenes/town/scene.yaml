# Scene "town": objects placed along any route (sim/render/scene_loader.cc).
# Assets are written by tools/make_scenes. Placeholder until the assets land.
name: town
