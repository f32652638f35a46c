saw_add_test(text_test SOURCES text_test.cpp LIBS firmware)
saw_add_test(handover_test SOURCES handover_test.cpp LIBS firmware)
saw_add_test(parameter_storage_test SOURCES parameter_storage_test.cpp LIBS saw_rig)
saw_add_test(full_cycle_test SOURCES full_cycle_test.cpp LIBS saw_rig)
saw_add_test(protocol_test SOURCES protocol_test.cpp LIBS saw_rig)
saw_add_test(faults_test SOURCES faults_test.cpp LIBS saw_rig)
saw_add_test(switching_and_features_test SOURCES switching_and_features_test.cpp LIBS saw_rig)
saw_add_test(interlock_property_test SOURCES interlock_property_test.cpp LIBS saw_rig)
if(SAW_SANITIZE)
  target_compile_definitions(interlock_property_test PRIVATE SAW_SANITIZED=1)
endif()
saw_add_test(docs_test SOURCES docs_test.cpp LIBS firmware)
saw_add_test(preemption_test SOURCES preemption_test.cpp LIBS saw_rig)
saw_add_test(supervisor_test
             SOURCES supervisor_sensor_test.cpp supervisor_converter_test.cpp
                     supervisor_deadline_test.cpp supervisor_reset_test.cpp
             LIBS saw_rig)
saw_add_test(interlock_test SOURCES interlock_test.cpp LIBS saw_rig)
