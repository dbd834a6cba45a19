# The `none` filter: poses pass unchanged.
yolotag_add_plugin(none filter)
