#include "model/rigidity.h"

namespace deepcap {

double RigidityOfLabel(int label) {
  switch (label) {
    case 0:
    case 5:
    case 6:
    case 7:
    case 10:
    case 12:
      return 10.0;  // background, upper clothes, dress, coat, jumpsuit, skirt
    case 9:
      return 15.0;  // pants
    case 8:
    case 11:
      return 50.0;  // socks, scarf
    case 1:
    case 2:
    case 3:
    case 4:
    case 13:
    case 14:
    case 15:
    case 16:
    case 17:
    case 18:
    case 19:
      return 200.0;  // hat, hair, glove, sunglasses, face, skin, shoes
    default:
      return -1.0;
  }
}

}  // namespace deepcap
