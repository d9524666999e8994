find_package(OpenSSL 3 REQUIRED)
# DDS Security keystore: X.509 and S/MIME (OpenSSL), the deployment and the documents derived from
# the topic table. No DDS.
add_library(tp_security pki.cpp documents.cpp keystore.cpp)
target_include_directories(tp_security PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_link_libraries(tp_security PUBLIC tp_topics PRIVATE OpenSSL::Crypto yaml-cpp)
