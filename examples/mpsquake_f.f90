! examples/mpsquake_f.f90: Fortran bindings of the mpsquake C API
! (include/mpsquake/mpsquake.h) through iso_c_binding (Fortran 2008).
!
! The interfaces mirror the C declarations one for one; the derived types
! are bind(c) copies of the C structs (same fields, same order). Strings
! passed in end with c_null_char; mpsq_error_text converts the library's
! messages to Fortran strings. See docs/c-api.md, "Fortran".
module mpsquake_f
  use, intrinsic :: iso_c_binding
  implicit none

  ! mpsq_status
  integer(c_int), parameter :: MPSQ_OK = 0, MPSQ_ERR_NULL = 1, MPSQ_ERR_ARGUMENT = 2, &
       MPSQ_ERR_SCENE = 3, MPSQ_ERR_IO = 4, MPSQ_ERR_STATE = 5, MPSQ_ERR_UNSTABLE = 6, &
       MPSQ_ERR_MEMORY = 7, MPSQ_ERR_INTERNAL = 8
  ! mpsq_field
  integer(c_int), parameter :: MPSQ_FIELD_UX = 0, MPSQ_FIELD_UY = 1, MPSQ_FIELD_THETA = 2, &
       MPSQ_FIELD_VX = 3, MPSQ_FIELD_VY = 4, MPSQ_FIELD_X0 = 5, MPSQ_FIELD_Y0 = 6

  type, bind(c) :: mpsq_options
     integer(c_int32_t) :: struct_size
     integer(c_int32_t) :: threads
     type(c_funptr) :: enqueue_task
     type(c_funptr) :: finish_task
     integer(c_int32_t) :: worker_count
     type(c_ptr) :: user_context
     integer(c_int32_t) :: host_base_input
     integer(c_int32_t) :: check_limits
  end type mpsq_options

  type, bind(c) :: mpsq_receiver_view
     integer(c_size_t) :: n_receivers
     integer(c_size_t) :: n_samples
     type(c_ptr) :: t, acc, vel, disp
  end type mpsq_receiver_view

  type, bind(c) :: mpsq_material
     real(c_double) :: density, shear_modulus, lame_lambda, damping_ratio
  end type mpsq_material

  !> A body from the host's arrays (c_loc of target arrays; see mpsquake.h)
  type, bind(c) :: mpsq_body
     integer(c_size_t) :: n
     type(c_ptr) :: x, y            ! real(c_double)(n)
     type(c_ptr) :: material        ! integer(c_int32_t)(n), 0-based material indices
     type(c_ptr) :: materials       ! type(mpsq_material)(n_materials)
     integer(c_size_t) :: n_materials
     real(c_double) :: D, re_over_D, period_x
     type(c_ptr) :: fixed           ! c_null_ptr or integer(c_int8_t)(n): 1 clamps
     type(c_ptr) :: bonds           ! c_null_ptr or integer(c_int32_t)(2, n_bonds), 0-based
     integer(c_size_t) :: n_bonds
     real(c_double) :: rayleigh_f1_hz, rayleigh_f2_hz, dt_factor, duration
  end type mpsq_body

  !> Pointers into the library's arrays, storage order, valid until the next step
  type, bind(c) :: mpsq_state_view
     integer(c_size_t) :: n
     integer(c_int32_t) :: single_precision
     type(c_ptr) :: id, material, x0, y0
     type(c_ptr) :: ux, uy, theta, vx, vy
     type(c_ptr) :: ux_f, uy_f, theta_f, vx_f, vy_f
  end type mpsq_state_view

  interface
     integer(c_int) function mpsq_create_from_arrays(body, opt, out, err, err_len) &
          bind(c, name="mpsq_create_from_arrays")
       import :: c_int, c_char, c_ptr, c_size_t, mpsq_options, mpsq_body
       type(mpsq_body), intent(in) :: body
       type(mpsq_options), intent(in) :: opt
       type(c_ptr), intent(out) :: out
       character(kind=c_char), dimension(*), intent(out) :: err
       integer(c_size_t), value :: err_len
     end function mpsq_create_from_arrays

     integer(c_int) function mpsq_state(s, view) bind(c, name="mpsq_state")
       import :: c_int, c_ptr, mpsq_state_view
       type(c_ptr), value :: s
       type(mpsq_state_view), intent(out) :: view
     end function mpsq_state

     integer(c_int) function mpsq_attach_output(s, dir) bind(c, name="mpsq_attach_output")
       import :: c_int, c_ptr, c_char
       type(c_ptr), value :: s
       character(kind=c_char), dimension(*), intent(in) :: dir
     end function mpsq_attach_output

     integer(c_int) function mpsq_version() bind(c, name="mpsq_version")
       import :: c_int
     end function mpsq_version

     subroutine mpsq_options_init(o) bind(c, name="mpsq_options_init")
       import :: mpsq_options
       type(mpsq_options), intent(out) :: o
     end subroutine mpsq_options_init

     integer(c_int) function mpsq_create_from_file(path, overrides, n_overrides, opt, out, err, err_len) &
          bind(c, name="mpsq_create_from_file")
       import :: c_int, c_char, c_ptr, c_size_t, mpsq_options
       character(kind=c_char), dimension(*), intent(in) :: path
       type(c_ptr), dimension(*), intent(in) :: overrides
       integer(c_size_t), value :: n_overrides
       type(mpsq_options), intent(in) :: opt
       type(c_ptr), intent(out) :: out
       character(kind=c_char), dimension(*), intent(out) :: err
       integer(c_size_t), value :: err_len
     end function mpsq_create_from_file

     subroutine mpsq_destroy(s) bind(c, name="mpsq_destroy")
       import :: c_ptr
       type(c_ptr), value :: s
     end subroutine mpsq_destroy

     type(c_ptr) function mpsq_last_error_c(s) bind(c, name="mpsq_last_error")
       import :: c_ptr
       type(c_ptr), value :: s
     end function mpsq_last_error_c

     integer(c_int) function mpsq_step(s, count) bind(c, name="mpsq_step")
       import :: c_int, c_ptr, c_size_t
       type(c_ptr), value :: s
       integer(c_size_t), value :: count
     end function mpsq_step

     integer(c_int) function mpsq_run_until(s, t) bind(c, name="mpsq_run_until")
       import :: c_int, c_ptr, c_double
       type(c_ptr), value :: s
       real(c_double), value :: t
     end function mpsq_run_until

     real(c_double) function mpsq_time(s) bind(c, name="mpsq_time")
       import :: c_ptr, c_double
       type(c_ptr), value :: s
     end function mpsq_time

     real(c_double) function mpsq_dt(s) bind(c, name="mpsq_dt")
       import :: c_ptr, c_double
       type(c_ptr), value :: s
     end function mpsq_dt

     real(c_double) function mpsq_duration(s) bind(c, name="mpsq_duration")
       import :: c_ptr, c_double
       type(c_ptr), value :: s
     end function mpsq_duration

     integer(c_int) function mpsq_over(s) bind(c, name="mpsq_over")
       import :: c_int, c_ptr
       type(c_ptr), value :: s
     end function mpsq_over

     integer(c_size_t) function mpsq_particle_count(s) bind(c, name="mpsq_particle_count")
       import :: c_size_t, c_ptr
       type(c_ptr), value :: s
     end function mpsq_particle_count

     integer(c_int) function mpsq_copy_field(s, f, dst, len) bind(c, name="mpsq_copy_field")
       import :: c_int, c_ptr, c_double, c_size_t
       type(c_ptr), value :: s
       integer(c_int), value :: f
       real(c_double), dimension(*), intent(out) :: dst
       integer(c_size_t), value :: len
     end function mpsq_copy_field

     integer(c_int) function mpsq_receivers(s, view) bind(c, name="mpsq_receivers")
       import :: c_int, c_ptr, mpsq_receiver_view
       type(c_ptr), value :: s
       type(mpsq_receiver_view), intent(out) :: view
     end function mpsq_receivers

     integer(c_int) function mpsq_set_base_input(s, vx, vy) bind(c, name="mpsq_set_base_input")
       import :: c_int, c_ptr, c_double
       type(c_ptr), value :: s
       real(c_double), value :: vx, vy
     end function mpsq_set_base_input

     integer(c_int) function mpsq_set_external_force(s, fx, fy, n) bind(c, name="mpsq_set_external_force")
       import :: c_int, c_ptr, c_size_t
       type(c_ptr), value :: s
       type(c_ptr), value :: fx, fy  ! the host's arrays (c_loc of a target array): read every step
       integer(c_size_t), value :: n
     end function mpsq_set_external_force

     integer(c_size_t) function c_strlen(p) bind(c, name="strlen")
       import :: c_size_t, c_ptr
       type(c_ptr), value :: p
     end function c_strlen
  end interface

contains

  !> The handle's last error message as a Fortran string.
  function mpsq_error_text(s) result(msg)
    type(c_ptr), intent(in) :: s
    character(len=:), allocatable :: msg
    type(c_ptr) :: p
    character(kind=c_char), pointer :: chars(:)
    integer :: i, n
    p = mpsq_last_error_c(s)
    n = int(c_strlen(p))
    call c_f_pointer(p, chars, [n])
    allocate(character(len=n) :: msg)
    do i = 1, n
       msg(i:i) = chars(i)
    end do
  end function mpsq_error_text

  !> A C string buffer (as filled by the create calls) up to its NUL.
  function mpsq_buffer_text(buf) result(msg)
    character(kind=c_char), dimension(:), intent(in) :: buf
    character(len=:), allocatable :: msg
    integer :: i, n
    n = 0
    do while (n < size(buf))
       if (buf(n + 1) == c_null_char) exit
       n = n + 1
    end do
    allocate(character(len=n) :: msg)
    do i = 1, n
       msg(i:i) = buf(i)
    end do
  end function mpsq_buffer_text
end module mpsquake_f
