#include "x11_shm.h"

#include <sys/ipc.h>
#include <sys/shm.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <string>

#include <X11/Xlib.h>
#include <xcb/shm.h>
#include <xcb/xcb.h>
#undef Status  // Xlib's int; wrinkle::Status is meant below

// GLFW's X11 accessors, as glfw3native.h declares them (that header, with GLFW_EXPOSE_NATIVE_X11,
// also includes Xrandr.h, whose package nothing else here needs).
extern "C" {
Display* glfwGetX11Display(void);
Window glfwGetX11Window(GLFWwindow* window);
}

#include "gpu/context.h"
#include "gpu/vk_check.h"

namespace wrinkle::samples {

struct X11ShmOutput::ShmImage {
  int shmid = -1;
  void* address = nullptr;
  VkDeviceSize size = 0;
  xcb_shm_seg_t segment = 0;
  bool attached = false;
  // Destroyed in this order (view, image, memory) before the segment is detached.
  UniqueMemory memory;
  UniqueImage image;
  UniqueImageView view;
  VkDeviceSize offset = 0;               // of the pixels in the segment
  std::uint32_t rowPixels = 0;           // row pitch / 4
  bool pending = false;                  // a ShmPutImage the server may still be reading
  xcb_get_input_focus_cookie_t after{};  // a request sent after it: its reply means it is done
};

namespace {

constexpr VkExternalMemoryHandleTypeFlagBits kHostMemory =
    VK_EXTERNAL_MEMORY_HANDLE_TYPE_HOST_ALLOCATION_BIT_EXT;
constexpr VkImageUsageFlags kUsage =
    VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;

// B, G, R, unused in memory: a TrueColor visual with these masks, 32 bits a pixel, LSB first.
Status checkVisual(xcb_connection_t* conn, xcb_window_t window, std::uint8_t* depth) {
  xcb_get_geometry_reply_t* geometry =
      xcb_get_geometry_reply(conn, xcb_get_geometry(conn, window), nullptr);
  xcb_get_window_attributes_reply_t* attributes =
      xcb_get_window_attributes_reply(conn, xcb_get_window_attributes(conn, window), nullptr);
  const bool known = geometry && attributes;
  *depth = geometry ? geometry->depth : 0;
  const xcb_visualid_t visual = attributes ? attributes->visual : 0;
  std::free(geometry);
  std::free(attributes);
  if (!known) return Error{"the window is not on this X connection"};
  const xcb_setup_t* setup = xcb_get_setup(conn);
  if (setup->image_byte_order != XCB_IMAGE_ORDER_LSB_FIRST) return Error{"a big-endian X server"};
  bool bits32 = false;
  for (auto f = xcb_setup_pixmap_formats_iterator(setup); f.rem; xcb_format_next(&f))
    if (f.data->depth == *depth) bits32 = f.data->bits_per_pixel == 32;
  bool bgrx = false;
  for (auto s = xcb_setup_roots_iterator(setup); s.rem; xcb_screen_next(&s))
    for (auto d = xcb_screen_allowed_depths_iterator(s.data); d.rem; xcb_depth_next(&d))
      for (auto v = xcb_depth_visuals_iterator(d.data); v.rem; xcb_visualtype_next(&v))
        if (v.data->visual_id == visual)
          bgrx = v.data->_class == XCB_VISUAL_CLASS_TRUE_COLOR && v.data->red_mask == 0xff0000 &&
                 v.data->green_mask == 0xff00 && v.data->blue_mask == 0xff;
  if (!bits32 || !bgrx) return Error{"the window's visual is not 8-bit BGRX"};
  return {};
}

Status checkDevice(const Context& ctx) {
  if (!ctx.hasDeviceExtension(VK_EXT_EXTERNAL_MEMORY_HOST_EXTENSION_NAME))
    return Error{"the device cannot import host memory (VK_EXT_external_memory_host)"};
  VkPhysicalDeviceExternalImageFormatInfo external{
      .sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_EXTERNAL_IMAGE_FORMAT_INFO,
      .handleType = kHostMemory};
  VkPhysicalDeviceImageFormatInfo2 info{
      .sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_IMAGE_FORMAT_INFO_2,
      .pNext = &external,
      .format = X11ShmOutput::kFormat,
      .type = VK_IMAGE_TYPE_2D,
      .tiling = VK_IMAGE_TILING_LINEAR,
      .usage = kUsage};
  VkExternalImageFormatProperties externalProps{
      .sType = VK_STRUCTURE_TYPE_EXTERNAL_IMAGE_FORMAT_PROPERTIES};
  VkImageFormatProperties2 props{.sType = VK_STRUCTURE_TYPE_IMAGE_FORMAT_PROPERTIES_2,
                                 .pNext = &externalProps};
  if (vkGetPhysicalDeviceImageFormatProperties2(ctx.physicalDevice(), &info, &props) !=
          VK_SUCCESS ||
      !(externalProps.externalMemoryProperties.externalMemoryFeatures &
        VK_EXTERNAL_MEMORY_FEATURE_IMPORTABLE_BIT))
    return Error{"the device cannot render into linear B8G8R8A8_SRGB images in host memory"};
  return {};
}

}  // namespace

Result<std::unique_ptr<X11ShmOutput>> X11ShmOutput::open(Context& ctx, GLFWwindow* window,
                                                         VkExtent2D size) {
  if (Status s = checkDevice(ctx); !s) return s.error();
  Display* display = glfwGetX11Display();
  if (!display) return Error{"the window is not an X11 one"};
  std::unique_ptr<X11ShmOutput> out(new X11ShmOutput(ctx));
  // A connection of its own: its replies never mix with GLFW's events.
  out->conn_ = xcb_connect(DisplayString(display), nullptr);
  if (xcb_connection_has_error(out->conn_)) return Error{"cannot connect to the X server again"};
  const xcb_query_extension_reply_t* shm = xcb_get_extension_data(out->conn_, &xcb_shm_id);
  if (!shm || !shm->present) return Error{"the X server has no MIT-SHM"};
  out->window_ = static_cast<std::uint32_t>(glfwGetX11Window(window));
  if (Status s = checkVisual(out->conn_, out->window_, &out->depth_); !s) return s.error();
  out->gc_ = xcb_generate_id(out->conn_);
  if (xcb_generic_error_t* e = xcb_request_check(
          out->conn_, xcb_create_gc_checked(out->conn_, out->gc_, out->window_, 0, nullptr))) {
    std::free(e);
    out->gc_ = 0;
    return Error{"cannot make a graphics context on the window"};
  }
  out->hostPointerProperties_ = reinterpret_cast<PFN_vkGetMemoryHostPointerPropertiesEXT>(
      vkGetDeviceProcAddr(ctx.device(), "vkGetMemoryHostPointerPropertiesEXT"));
  VkPhysicalDeviceExternalMemoryHostPropertiesEXT host{
      .sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_EXTERNAL_MEMORY_HOST_PROPERTIES_EXT};
  VkPhysicalDeviceProperties2 props{.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2,
                                    .pNext = &host};
  vkGetPhysicalDeviceProperties2(ctx.physicalDevice(), &props);
  out->importAlignment_ = std::max<VkDeviceSize>(host.minImportedHostPointerAlignment,
                                                 VkDeviceSize(sysconf(_SC_PAGESIZE)));
  if (Status s = out->resize(size); !s) return s.error();
  return out;
}

X11ShmOutput::X11ShmOutput(Context& ctx) : ctx_(ctx) {}

X11ShmOutput::~X11ShmOutput() {
  destroyImages();
  if (conn_) {
    if (gc_) xcb_free_gc(conn_, gc_);
    xcb_disconnect(conn_);
  }
}

void X11ShmOutput::destroyImages() {
  for (auto& image : images_) {
    (void)waitForServer(*image);  // the server must be done with the segment
    image->view.reset();
    image->image.reset();
    image->memory.reset();
    if (image->attached) xcb_shm_detach(conn_, image->segment);
    if (image->address) shmdt(image->address);
  }
  if (conn_) xcb_flush(conn_);
  images_.clear();
}

Status X11ShmOutput::resize(VkExtent2D size) {
  if (!images_.empty() && size.width == extent_.width && size.height == extent_.height) return {};
  destroyImages();
  extent_ = size;
  for (std::uint32_t i = 0; i < kImageCount; ++i) {
    images_.push_back(std::make_unique<ShmImage>());
    if (Status s = makeImage(*images_.back()); !s) {
      destroyImages();
      return s;
    }
    ctx_.setName(images_.back()->image.get(), VK_OBJECT_TYPE_IMAGE,
                 "window.shm.image" + std::to_string(i));
  }
  next_ = 0;
  return {};
}

// A linear image, then a segment of its size that the server attaches (read only), then that
// memory imported and bound to the image.
Status X11ShmOutput::makeImage(ShmImage& out) {
  VkDevice device = ctx_.device();
  VkExternalMemoryImageCreateInfo external{
      .sType = VK_STRUCTURE_TYPE_EXTERNAL_MEMORY_IMAGE_CREATE_INFO, .handleTypes = kHostMemory};
  VkImageCreateInfo info{.sType = VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO,
                         .pNext = &external,
                         .imageType = VK_IMAGE_TYPE_2D,
                         .format = kFormat,
                         .extent = {extent_.width, extent_.height, 1},
                         .mipLevels = 1,
                         .arrayLayers = 1,
                         .samples = VK_SAMPLE_COUNT_1_BIT,
                         .tiling = VK_IMAGE_TILING_LINEAR,
                         .usage = kUsage,
                         .sharingMode = VK_SHARING_MODE_EXCLUSIVE,
                         .initialLayout = VK_IMAGE_LAYOUT_UNDEFINED};
  VK_CHECK(vkCreateImage(device, &info, nullptr, out.image.receive(device)));
  VkMemoryRequirements req;
  vkGetImageMemoryRequirements(device, out.image.get(), &req);
  const VkImageSubresource color{VK_IMAGE_ASPECT_COLOR_BIT, 0, 0};
  VkSubresourceLayout layout;
  vkGetImageSubresourceLayout(device, out.image.get(), &color, &layout);
  if (layout.rowPitch % 4 != 0) return Error{"the device's linear rows are not whole pixels"};
  out.offset = layout.offset;
  out.rowPixels = std::uint32_t(layout.rowPitch / 4);
  const VkDeviceSize align = std::max(importAlignment_, req.alignment);
  out.size = (req.size + align - 1) / align * align;

  out.shmid = shmget(IPC_PRIVATE, out.size, IPC_CREAT | 0600);
  if (out.shmid < 0) return Error{"shmget failed for the window's images"};
  out.address = shmat(out.shmid, nullptr, 0);
  if (out.address == reinterpret_cast<void*>(-1)) out.address = nullptr;
  out.segment = xcb_generate_id(conn_);
  xcb_generic_error_t* refused =
      out.address ? xcb_request_check(conn_, xcb_shm_attach_checked(conn_, out.segment,
                                                                    std::uint32_t(out.shmid), 1))
                  : nullptr;
  out.attached = out.address && !refused;
  std::free(refused);
  shmctl(out.shmid, IPC_RMID, nullptr);  // gone once both sides have detached
  if (!out.attached) return Error{"the X server cannot attach this process's shared memory"};

  VkMemoryHostPointerPropertiesEXT pointer{
      .sType = VK_STRUCTURE_TYPE_MEMORY_HOST_POINTER_PROPERTIES_EXT};
  VK_CHECK(hostPointerProperties_(device, kHostMemory, out.address, &pointer));
  VkImportMemoryHostPointerInfoEXT import{
      .sType = VK_STRUCTURE_TYPE_IMPORT_MEMORY_HOST_POINTER_INFO_EXT,
      .handleType = kHostMemory,
      .pHostPointer = out.address};
  VkMemoryAllocateInfo alloc{
      .sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO,
      .pNext = &import,
      .allocationSize = out.size,
      .memoryTypeIndex = ctx_.findMemoryType(pointer.memoryTypeBits & req.memoryTypeBits,
                                             VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT)};
  VK_CHECK(vkAllocateMemory(device, &alloc, nullptr, out.memory.receive(device)));
  VK_CHECK(vkBindImageMemory(device, out.image.get(), out.memory.get(), 0));
  VkImageViewCreateInfo view{.sType = VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO,
                             .image = out.image.get(),
                             .viewType = VK_IMAGE_VIEW_TYPE_2D,
                             .format = kFormat,
                             .subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1}};
  VK_CHECK(vkCreateImageView(device, &view, nullptr, out.view.receive(device)));
  return {};
}

// The reply to the request sent after the image's ShmPutImage: the server has finished reading
// the segment. Errors from the put itself (sent unchecked) arrive as events before it.
Status X11ShmOutput::waitForServer(ShmImage& image) {
  if (!image.pending) return {};
  image.pending = false;
  xcb_generic_error_t* error = nullptr;
  xcb_get_input_focus_reply_t* reply = xcb_get_input_focus_reply(conn_, image.after, &error);
  std::free(reply);
  std::free(error);
  if (!reply) return Error{"the X server connection was lost"};
  while (xcb_generic_event_t* event = xcb_poll_for_event(conn_)) {
    const bool failed = event->response_type == 0;
    const int code = failed ? reinterpret_cast<xcb_generic_error_t*>(event)->error_code : 0;
    std::free(event);
    if (failed) return Error{"the X server refused a frame (X error " + std::to_string(code) + ")"};
  }
  return {};
}

VkImage X11ShmOutput::image(std::uint32_t i) const { return images_[i]->image.get(); }
VkImageView X11ShmOutput::view(std::uint32_t i) const { return images_[i]->view.get(); }

Result<std::uint32_t> X11ShmOutput::acquire() {
  const std::uint32_t i = next_;
  next_ = (next_ + 1) % kImageCount;
  if (Status s = waitForServer(*images_[i]); !s) return s.error();
  return i;
}

Status X11ShmOutput::present(std::uint32_t i) {
  ShmImage& image = *images_[i];
  xcb_shm_put_image(conn_, window_, gc_, std::uint16_t(image.rowPixels),
                    std::uint16_t(extent_.height), 0, 0, std::uint16_t(extent_.width),
                    std::uint16_t(extent_.height), 0, 0, depth_, XCB_IMAGE_FORMAT_Z_PIXMAP, 0,
                    image.segment, std::uint32_t(image.offset));
  image.after = xcb_get_input_focus(conn_);
  image.pending = true;
  if (xcb_flush(conn_) <= 0) return Error{"the X server connection was lost"};
  return {};
}

}  // namespace wrinkle::samples
