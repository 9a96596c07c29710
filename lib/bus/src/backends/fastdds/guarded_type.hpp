#ifndef OMNI_BUS_FASTDDS_GUARDED_TYPE_HPP
#define OMNI_BUS_FASTDDS_GUARDED_TYPE_HPP

#include <fastdds/dds/topic/TopicDataType.hpp>

#include <memory>

namespace omni::bus::fastdds {

// fastddsgen's deserialize catches only Fast CDR's NotEnoughMemoryException. Any other (a
// boolean byte that is neither 0 nor 1, from a foreign or broken writer) leaves Fast DDS's take
// uncaught with the sample still in the reader's history, and out of a DDS thread it ends the
// process. This wraps the generated type support, the same on the wire, and turns such a sample
// into a failed deserialisation that the taking thread can ask about; Fast DDS takes it out of
// the history either way.
class GuardedType final : public eprosima::fastdds::dds::TopicDataType {
 public:
  explicit GuardedType(eprosima::fastdds::dds::TopicDataType* generated);

  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override;
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override;
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override;
  void* createData() override;
  void deleteData(void* data) override;
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle,
              bool force_md5 = false) override;
  bool is_bounded() const override;
  bool is_plain() const override;
  bool construct_sample(void* memory) const override;

  // How many samples failed to decode on this thread since the last call; resets the count.
  static int take_failures();
  // Whether the last sample decoded on this thread decoded: Fast DDS's take skips one that does
  // not and hands out the next, which it decodes into the same buffer.
  static bool last_decoded();

 private:
  std::unique_ptr<eprosima::fastdds::dds::TopicDataType> generated_;
};

}  // namespace omni::bus::fastdds

#endif  // OMNI_BUS_FASTDDS_GUARDED_TYPE_HPP
