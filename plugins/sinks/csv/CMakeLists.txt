yolotag_add_plugin(csv sink SOURCES csv_sink.cpp csv_rows.cpp)
yolotag_add_plugin_test(test_csv_sink SOURCES test_csv_sink.cpp)
