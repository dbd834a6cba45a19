yolotag_add_plugin(none filter SOURCES none_filter.cpp)
