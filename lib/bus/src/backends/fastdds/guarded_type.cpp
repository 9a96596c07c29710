#include "guarded_type.hpp"

namespace omni::bus::fastdds {

namespace {
thread_local int t_failures = 0;
thread_local bool t_last_decoded = false;
}  // namespace

GuardedType::GuardedType(eprosima::fastdds::dds::TopicDataType* generated) : generated_(generated) {
  setName(generated_->getName());
  m_typeSize = generated_->m_typeSize;
  m_isGetKeyDefined = generated_->m_isGetKeyDefined;
  auto_fill_type_object(generated_->auto_fill_type_object());
  auto_fill_type_information(generated_->auto_fill_type_information());
  if (generated_->type_identifier()) type_identifier(*generated_->type_identifier());
  if (generated_->type_object()) type_object(*generated_->type_object());
  if (generated_->type_information()) type_information(*generated_->type_information());
}

bool GuardedType::serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) {
  return generated_->serialize(data, payload);
}

bool GuardedType::deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) {
  bool ok = false;
  try {
    ok = generated_->deserialize(payload, data);
  } catch (...) {
    // Nothing about the bytes is worth keeping; the reader says what was dropped.
    ok = false;
  }
  if (!ok) ++t_failures;
  t_last_decoded = ok;
  return ok;
}

std::function<uint32_t()> GuardedType::getSerializedSizeProvider(void* data) {
  return generated_->getSerializedSizeProvider(data);
}

void* GuardedType::createData() {
  return generated_->createData();
}

void GuardedType::deleteData(void* data) {
  generated_->deleteData(data);
}

bool GuardedType::getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle,
                         bool force_md5) {
  return generated_->getKey(data, handle, force_md5);
}

bool GuardedType::is_bounded() const {
  return generated_->is_bounded();
}

bool GuardedType::is_plain() const {
  return generated_->is_plain();
}

bool GuardedType::construct_sample(void* memory) const {
  return generated_->construct_sample(memory);
}

int GuardedType::take_failures() {
  const int failures = t_failures;
  t_failures = 0;
  return failures;
}

bool GuardedType::last_decoded() {
  return t_last_decoded;
}

}  // namespace omni::bus::fastdds
